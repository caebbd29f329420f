// graspwell show: builds the three.js scene of a grasp from the Scene JSON embedded in
// the page (src/view/mod.rs documents every field). W is the palm frame, z up; SI
// units (m, N). Colours mean the same as in the SVG (src/view/svg.rs).
(function () {
  'use strict';
  var scene = JSON.parse(document.getElementById('scene-data').textContent);
  var COLORS = {
    preload: 0x1f5fbf, limit: 0xd62728, direction: 0x2a9d2a, binding: 0xff7f0e,
    deformed: 0x8e44ad, palm: 0x8a949e, finger: 0xb8c2cc, pad: 0xe8d9a8,
    beam: 0xc8a165, cone: 0x9ecae1
  };
  var hex = function (c) { return '#' + c.toString(16).padStart(6, '0'); };
  var counts = { links: 0, visuals: 0, contacts: 0, cones: 0, arrows: 0 };

  function sig(v, d) {
    if (v === 0 || !isFinite(v)) return String(v);
    var e = Math.floor(Math.log10(Math.abs(v)));
    if (e < -4 || e >= 6) return v.toExponential(d - 1);
    return String(parseFloat(v.toFixed(Math.max(0, d - 1 - e))));
  }

  // A Matrix4 from a Pose {translation, rotation (row-major)}.
  function matrixOf(pose) {
    var r = pose.rotation, t = pose.translation;
    var m = new THREE.Matrix4();
    m.set(r[0][0], r[0][1], r[0][2], t[0],
          r[1][0], r[1][1], r[1][2], t[1],
          r[2][0], r[2][1], r[2][2], t[2],
          0, 0, 0, 1);
    return m;
  }
  function place(obj, pose) {
    obj.matrixAutoUpdate = false;
    obj.matrix.copy(matrixOf(pose));
    return obj;
  }
  function material(color, opacity) {
    return new THREE.MeshStandardMaterial({
      color: color, roughness: 0.7, metalness: 0.05,
      transparent: opacity < 1, opacity: opacity, depthWrite: opacity >= 1
    });
  }
  // Rows of three numbers (vertices, triangles) into one typed array, by a loop: a
  // spread or `concat.apply` passes every row as an argument, and Chromium throws a
  // RangeError beyond about 120,000 of them (a mesh of that many triangles).
  function flat3(rows, Typed) {
    var out = new Typed(3 * rows.length);
    for (var i = 0; i < rows.length; i++) {
      out[3 * i] = rows[i][0];
      out[3 * i + 1] = rows[i][1];
      out[3 * i + 2] = rows[i][2];
    }
    return out;
  }
  // three.js cylinders run along y; URDF cylinders along z: turn them.
  var Y_TO_Z = new THREE.Matrix4().makeRotationX(Math.PI / 2);
  var Y_TO_X = new THREE.Matrix4().makeRotationZ(-Math.PI / 2);

  var world = new THREE.Scene();
  world.background = new THREE.Color(0xf4f4f2);
  var root = new THREE.Group();
  world.add(root);

  // Links of the hand.
  scene.links.forEach(function (link) {
    var drawn = 0;
    link.visuals.forEach(function (v) {
      var g = v.geometry, geo = null, turn = null;
      if (g.shape === 'box') geo = new THREE.BoxGeometry(g.size[0], g.size[1], g.size[2]);
      else if (g.shape === 'cylinder') { geo = new THREE.CylinderGeometry(g.radius, g.radius, g.length, 32); turn = Y_TO_Z; }
      else if (g.shape === 'capsule') { geo = new THREE.CapsuleGeometry(g.radius, g.length, 8, 24); turn = Y_TO_Z; }
      else if (g.shape === 'sphere') geo = new THREE.SphereGeometry(g.radius, 32, 16);
      else if (g.shape === 'mesh' && g.mesh) {
        geo = new THREE.BufferGeometry();
        geo.setAttribute('position', new THREE.BufferAttribute(flat3(g.mesh.vertices, Float32Array), 3));
        geo.setIndex(new THREE.BufferAttribute(flat3(g.mesh.triangles, Uint32Array), 1));
        geo.computeVertexNormals();
      }
      if (!geo) return; // a mesh file that could not be read (the legend says so)
      if (turn) geo.applyMatrix4(turn);
      var mesh = new THREE.Mesh(geo, material(link.finger ? COLORS.finger : COLORS.palm, 1));
      mesh.name = 'link:' + link.name;
      root.add(place(mesh, v.x_wv));
      counts.visuals++;
      drawn++;
    });
    if (drawn > 0) counts.links++;
  });

  // Pads.
  scene.pads.forEach(function (p) {
    var m = new THREE.Mesh(new THREE.SphereGeometry(p.radius, 24, 12), material(COLORS.pad, 0.85));
    m.position.set(p.centre[0], p.centre[1], p.centre[2]);
    m.name = 'pad:' + p.finger;
    root.add(m);
  });

  // The object.
  var obj = scene.object;
  if (obj.cylinder) {
    var bg = new THREE.CylinderGeometry(obj.cylinder.radius, obj.cylinder.radius, obj.cylinder.length, 32);
    bg.applyMatrix4(Y_TO_X);
    var beam = new THREE.Mesh(bg, material(COLORS.beam, 0.8));
    beam.name = 'object';
    root.add(place(beam, obj.x_wo));
  }
  if (obj.mesh) {
    var mg = new THREE.BufferGeometry();
    mg.setAttribute('position', new THREE.BufferAttribute(flat3(obj.mesh.vertices, Float32Array), 3));
    mg.setIndex(new THREE.BufferAttribute(flat3(obj.mesh.triangles, Uint32Array), 1));
    mg.computeVertexNormals();
    root.add(place(new THREE.Mesh(mg, material(COLORS.beam, 0.8)), obj.x_wo));
  }
  if (obj.deformed_axis.length > 1) {
    var pts = obj.deformed_axis.map(function (p) { return new THREE.Vector3(p[0], p[1], p[2]); });
    var line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
      new THREE.LineBasicMaterial({ color: COLORS.deformed, linewidth: 2 }));
    line.name = 'deformed-axis';
    root.add(line);
  }

  function arrow(from, vec, color, name) {
    var v = new THREE.Vector3(vec[0], vec[1], vec[2]);
    var len = v.length();
    if (!(len > 0)) return;
    var a = new THREE.ArrowHelper(v.clone().normalize(), new THREE.Vector3(from[0], from[1], from[2]),
      len, color, Math.min(0.3 * len, 0.008), Math.min(0.15 * len, 0.004));
    a.name = name;
    // Forces are the point of the picture: draw them over the links that hide them.
    a.traverse(function (o) {
      if (o.material) { o.material.depthTest = false; o.material.transparent = true; }
      o.renderOrder = 10;
    });
    root.add(a);
    counts.arrows++;
  }
  var fs = scene.scales.force, ch = scene.scales.cone_height;

  // Contacts: frames, cones, forces.
  scene.contacts.forEach(function (c) {
    var frame = new THREE.AxesHelper(0.008);
    frame.name = 'contact-frame:' + c.index;
    root.add(place(frame, c.x_wc));
    counts.contacts++;
    var r = ch * Math.min(Math.tan(c.cone_half_angle), 3);
    // A cone with its apex at the contact, opening along the inward normal (z of C).
    var cg = new THREE.ConeGeometry(r, ch, 32, 1, true);
    cg.applyMatrix4(new THREE.Matrix4().makeRotationX(-Math.PI / 2));
    cg.applyMatrix4(new THREE.Matrix4().makeTranslation(0, 0, ch / 2));
    var cm = new THREE.MeshStandardMaterial({
      color: c.binding ? COLORS.binding : COLORS.cone, transparent: true,
      opacity: c.binding ? 0.5 : 0.3, side: THREE.DoubleSide, depthWrite: false
    });
    var cone = new THREE.Mesh(cg, cm);
    cone.name = 'cone:' + c.index;
    root.add(place(cone, c.x_wc));
    counts.cones++;
    var p = c.x_wc.translation;
    arrow(p, c.f_w_preload.map(function (f) { return f * fs; }), COLORS.preload, 'force-preload:' + c.index);
    if (c.f_w_limit) {
      arrow(c.p_w_limit, c.f_w_limit.map(function (f) { return f * fs; }), COLORS.limit, 'force-limit:' + c.index);
    }
    if (c.binding) {
      var ring = new THREE.Mesh(new THREE.TorusGeometry(0.004, 0.0008, 8, 32),
        new THREE.MeshBasicMaterial({ color: COLORS.binding }));
      ring.name = 'binding:' + c.index;
      root.add(place(ring, c.x_wc));
    }
  });

  // The disturbance direction, at O's origin.
  var d = scene.direction;
  if (d) {
    var f = d.wrench.slice(0, 3), m = d.wrench.slice(3, 6);
    var v = Math.hypot(f[0], f[1], f[2]) > 0 ? f : m;
    var n = Math.hypot(v[0], v[1], v[2]);
    if (n > 0) {
      arrow(obj.x_wo.translation, v.map(function (x) { return x / n * scene.scales.direction; }),
        COLORS.direction, 'direction');
    }
  }

  // Lights, camera, controls: the camera looks at the scene's centre from the front
  // (-y) and above, z up.
  world.add(new THREE.AmbientLight(0xffffff, 0.6));
  var sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(0.3, -0.5, 0.8);
  world.add(sun);
  var box = new THREE.Box3();
  root.updateMatrixWorld(true);
  box.setFromObject(root);
  var centre = box.getCenter(new THREE.Vector3());
  var size = box.getSize(new THREE.Vector3()).length() || 0.3;
  var el = document.getElementById('view');
  var camera = new THREE.PerspectiveCamera(35, 1, size / 100, size * 20);
  camera.up.set(0, 0, 1);
  camera.position.set(centre.x + 0.35 * size, centre.y - 1.4 * size, centre.z + 0.6 * size);
  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  el.appendChild(renderer.domElement);
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  function resize() {
    var w = el.clientWidth || 800, h = el.clientHeight || 600;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  window.addEventListener('resize', function () { resize(); renderer.render(world, camera); });
  controls.addEventListener('change', function () { renderer.render(world, camera); });
  resize();
  renderer.render(world, camera);

  // Legend.
  var L = [];
  var key = function (c) { return '<span class="key" style="background:' + hex(c) + '"></span>'; };
  var esc = function (s) { return String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;'); };
  L.push('<p>hand <b>' + esc(scene.hand) + '</b>, ' + esc(scene.variant) + ', squeeze &lambda; = ' +
    sig(scene.lambda, 4) + ' N, ' + esc(scene.mode) + ' mode' + (scene.plan ? ', best grasp of ' + esc(scene.plan) : '') + '</p>');
  if (d) {
    L.push('<p>' + key(COLORS.direction) + 'disturbance <b>' + esc(d.name) + '</b> at O\'s origin: &alpha;<sub>max</sub> = <b>' +
      sig(d.alpha_max, 5) + ' N</b>, limited by <b>' + esc(d.binding.label) + '</b></p>');
  }
  L.push('<p>' + key(COLORS.preload) + 'contact forces at the preload (finger on object); arrows 1 N = ' + sig(fs * 1e3, 3) + ' mm</p>');
  if (d) L.push('<p>' + key(COLORS.limit) + 'contact forces at the limit state (&alpha; = &alpha;<sub>max</sub>)</p>');
  L.push('<p>' + key(COLORS.cone) + 'friction cones, half-angle atan(&mu;), apex at the contact; ' +
    key(COLORS.binding) + 'the binding contact</p>');
  L.push('<p>contact frames C: x red, y green, z blue (the inward normal)</p>');
  if (obj.deformed_axis.length > 1) {
    L.push('<p>' + key(COLORS.deformed) + 'beam axis deflected at the limit, exaggerated &times;' + sig(obj.exaggeration, 3) +
      ' (largest true deflection ' + sig(obj.max_deflection * 1e3, 3) + ' mm)</p>');
  }
  L.push('<p>object: ' + esc(obj.note) + '</p>');
  scene.notes.forEach(function (n) { if (n !== obj.note) L.push('<p>' + esc(n) + '</p>'); });
  var rows = scene.directions.map(function (x) {
    return '<tr class="' + (d && x.index === d.index ? 'sel' : '') + '"><td>' + x.index + '</td><td>' + esc(x.name) +
      '</td><td>' + sig(x.alpha_max, 5) + '</td><td>' + esc(x.binding_label) + '</td></tr>';
  });
  if (rows.length) {
    L.push('<table><tr><td>k</td><td>direction</td><td>&alpha;<sub>max</sub> (N)</td><td>binding</td></tr>' + rows.join('') + '</table>');
  }
  L.push('<p>units: m, N, N m, rad; everything in W (the palm frame, z up). Drag to turn, scroll to zoom.</p>');
  document.getElementById('legend').insertAdjacentHTML('beforeend', L.join('\n'));

  // What was built, for tests and scripts.
  window.graspwellScene = counts;
  var st = document.getElementById('graspwell-status');
  st.dataset.links = counts.links;
  st.dataset.visuals = counts.visuals;
  st.dataset.contacts = counts.contacts;
  st.dataset.cones = counts.cones;
  st.dataset.errors = window.graspwellErrors.length;
  st.dataset.errorText = window.graspwellErrors.join(' | ');
  st.dataset.state = 'ready';
})();

//! `graspwell show`'s page in a real browser: headless Chromium (Debian's `chromium`,
//! which .ci/run installs where it is absent) loads the HTML written for the paper's
//! scenario from a file, offline, and
//! - renders it without errors (none recorded by the page, which catches uncaught
//!   exceptions and console.error, and no error on Chromium's console log);
//! - builds the expected scene: one object per URDF link with visuals, per contact,
//!   per cone (the counts the page's script publishes on `#graspwell-status`);
//! - shows a picture: a screenshot of the 3-D view that is not blank (its pixels vary,
//!   and a good part of them differ from the background).
//!
//! Skips, saying so, where Chromium is absent (set GRASPWELL_CHROMIUM to use another
//! binary).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("GRASPWELL_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        let found = std::env::var_os("PATH").and_then(|paths| {
            std::env::split_paths(&paths)
                .map(|d| d.join(name))
                .find(|p| p.is_file())
        });
        if found.is_some() {
            return found;
        }
    }
    None
}

struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!(
            "graspwell-show-browser-{}-{name}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run headless Chromium on `page` with `extra` arguments (a fresh profile each time,
/// nothing from the network); returns (stdout, stderr). A browser that hangs is killed
/// after two minutes (a guard against a hang, not a speed check).
fn browse(chrome: &Path, dir: &Path, page: &Path, extra: &[String]) -> (String, String) {
    let profile = dir.join(format!("profile-{}", extra.len()));
    let mut child = Command::new(chrome)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            // WebGL on the CPU: there is no GPU on these machines.
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--enable-logging=stderr",
            "--v=0",
            "--hide-scrollbars",
            "--window-size=1200,800",
            "--virtual-time-budget=10000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", chrome.display()));
    let out = child.stdout.take().unwrap();
    let err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || std::io::read_to_string(out).unwrap_or_default());
    let t_err = std::thread::spawn(move || std::io::read_to_string(err).unwrap_or_default());
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        match child.try_wait().unwrap() {
            Some(_) => break,
            None if Instant::now() > deadline => {
                let _ = child.kill();
                let _ = child.wait();
                panic!(
                    "{} did not finish within 120 s on {}",
                    chrome.display(),
                    page.display()
                );
            }
            None => std::thread::sleep(Duration::from_millis(50)),
        }
    }
    (t_out.join().unwrap(), t_err.join().unwrap())
}

/// The value of `data-NAME="..."` on the status element of a dumped DOM.
fn status_attr(dom: &str, name: &str) -> String {
    let i = dom.find(r#"id="graspwell-status""#).unwrap_or_else(|| {
        panic!(
            "no status element in the DOM:\n{}",
            &dom[..dom.len().min(2000)]
        )
    });
    let tag_end = i + dom[i..].find('>').unwrap();
    let tag = &dom[i..tag_end];
    let key = format!("data-{name}=\"");
    let j = tag
        .find(&key)
        .unwrap_or_else(|| panic!("no data-{name} on the status element: {tag}"))
        + key.len();
    tag[j..j + tag[j..].find('"').unwrap()].to_string()
}

#[test]
fn the_page_renders_the_paper_grasp_in_headless_chromium() {
    let Some(chrome) = chromium() else {
        eprintln!(
            "SKIPPED the_page_renders_the_paper_grasp_in_headless_chromium: no chromium on PATH \
             (apt-get install chromium, as .ci/run does, or set GRASPWELL_CHROMIUM)"
        );
        return;
    };
    let dir = Scratch::new("paper");
    let page = dir.0.join("paper.html");
    let o = Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .args(["show"])
        .arg(root().join("examples/paper_table1.toml"))
        .arg("--out")
        .arg(&page)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // What the page built, and what went wrong on it.
    let (dom, log) = browse(&chrome, &dir.0, &page, &["--dump-dom".into()]);
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    let bad: Vec<&&str> = console
        .iter()
        .filter(|l| l.to_ascii_lowercase().contains("error") || l.contains("Uncaught"))
        .collect();
    assert!(bad.is_empty(), "errors on the console: {bad:#?}");
    assert_eq!(status_attr(&dom, "state"), "ready", "console: {console:#?}");
    assert_eq!(
        status_attr(&dom, "errors"),
        "0",
        "{}",
        status_attr(&dom, "error-text")
    );
    // robots/paper_hand.urdf: the palm and 3 links per finger carry visuals.
    let robot = graspwell::hand::read_urdf(&root().join("robots/paper_hand.urdf")).unwrap();
    let links = robot.links.iter().filter(|l| !l.visual.is_empty()).count();
    let visuals: usize = robot.links.iter().map(|l| l.visual.len()).sum();
    assert_eq!(status_attr(&dom, "links"), links.to_string());
    assert_eq!(status_attr(&dom, "visuals"), visuals.to_string());
    assert_eq!(status_attr(&dom, "contacts"), "3");
    assert_eq!(status_attr(&dom, "cones"), "3");
    // The legend names the result.
    assert!(dom.contains("friction at contact"), "legend");

    // A picture, not a blank canvas.
    let shot = dir.0.join("shot.png");
    browse(
        &chrome,
        &dir.0,
        &page,
        &[format!("--screenshot={}", shot.display())],
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).unwrap_or_else(|e| panic!("no screenshot: {e}")),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let (w, h) = (info.width as usize, info.height as usize);
    let ch = info.color_type.samples();
    assert!(ch >= 3, "{:?}", info.color_type);
    // The 3-D view: the window less the 360 px legend on the right.
    let view_w = w.saturating_sub(360);
    let (mut n, mut sum, mut sum2, mut off_bg) = (0.0, 0.0, 0.0, 0usize);
    for y in 0..h {
        for x in 0..view_w {
            let p = &buf[(y * w + x) * ch..(y * w + x) * ch + 3];
            let lum = 0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64;
            n += 1.0;
            sum += lum;
            sum2 += lum * lum;
            // The page's background is #f4f4f2.
            if (p[0] as i32 - 0xf4).abs() + (p[1] as i32 - 0xf4).abs() + (p[2] as i32 - 0xf2).abs()
                > 24
            {
                off_bg += 1;
            }
        }
    }
    let var = sum2 / n - (sum / n) * (sum / n);
    assert!(
        var > 100.0,
        "screenshot nearly uniform: luminance variance {var}"
    );
    let share = off_bg as f64 / n;
    assert!(
        share > 0.05,
        "only {:.1} % of the view is not background",
        100.0 * share
    );
}

/// A binary STL of a flat grid in the x-y plane of its frame: `n` by `n` vertices over
/// [-a, a] by [-b, b] (m), two triangles per cell, 2 (n - 1)^2 in all.
fn grid_stl(n: usize, a: f32, b: f32) -> Vec<u8> {
    let tris = 2 * (n - 1) * (n - 1);
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&(tris as u32).to_le_bytes());
    let p = |i: usize, j: usize| {
        [
            -a + 2.0 * a * i as f32 / (n - 1) as f32,
            -b + 2.0 * b * j as f32 / (n - 1) as f32,
            0.0f32,
        ]
    };
    let mut put = |v: [[f32; 3]; 3]| {
        for x in [0.0f32, 0.0, 1.0] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        for c in v.iter().flatten() {
            out.extend_from_slice(&c.to_le_bytes());
        }
        out.extend_from_slice(&[0, 0]);
    };
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            put([p(i, j), p(i + 1, j), p(i + 1, j + 1)]);
            put([p(i, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    out
}

#[test]
fn a_page_with_a_mesh_of_133_000_triangles_renders_in_headless_chromium() {
    let Some(chrome) = chromium() else {
        eprintln!(
            "SKIPPED a_page_with_a_mesh_of_133_000_triangles_renders_in_headless_chromium: no \
             chromium on PATH (apt-get install chromium, as .ci/run does, or set GRASPWELL_CHROMIUM)"
        );
        return;
    };
    // The paper hand with its palm as an STL grid: more triangles than a JavaScript
    // call takes arguments (about 120,000 in Chromium), as a robot's meshes often have.
    let dir = Scratch::new("mesh");
    let n = 259;
    let stl = grid_stl(n, 0.12, 0.085);
    let tris = 2 * (n - 1) * (n - 1);
    assert_eq!(tris, 133_128);
    std::fs::write(dir.0.join("palm.stl"), &stl).unwrap();
    let urdf = std::fs::read_to_string(root().join("robots/paper_hand.urdf")).unwrap();
    let palm_box = r#"<geometry><box size="0.24 0.17 0.02"/></geometry>"#;
    assert_eq!(urdf.matches(palm_box).count(), 1);
    let urdf = urdf.replacen(
        palm_box,
        r#"<geometry><mesh filename="palm.stl"/></geometry>"#,
        1,
    );
    std::fs::write(dir.0.join("paper_hand.urdf"), urdf).unwrap();
    std::fs::copy(
        root().join("robots/paper_hand.toml"),
        dir.0.join("paper_hand.toml"),
    )
    .unwrap();
    let scen = std::fs::read_to_string(root().join("examples/paper_table1.toml"))
        .unwrap()
        .replace("../robots/paper_hand.toml", "paper_hand.toml");
    std::fs::write(dir.0.join("grasp.toml"), scen).unwrap();
    let page = dir.0.join("mesh.html");
    let o = Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .arg("show")
        .arg(dir.0.join("grasp.toml"))
        .arg("--out")
        .arg(&page)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The scene holds every triangle of the file.
    let sc = graspwell::io::load_scenario(&dir.0.join("grasp.toml")).unwrap();
    let scene =
        graspwell::view::build_scene(&sc, None, &graspwell::view::ShowOptions::default()).unwrap();
    let palm = scene.links.iter().find(|l| l.name == "palm").unwrap();
    match &palm.visuals[0].geometry {
        graspwell::view::Geometry::Mesh { mesh: Some(m), .. } => {
            assert_eq!(m.triangles.len(), tris);
            assert_eq!(m.vertices.len(), n * n);
        }
        other => panic!("palm: {other:?}"),
    }

    let (dom, log) = browse(&chrome, &dir.0, &page, &["--dump-dom".into()]);
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    let bad: Vec<&&str> = console
        .iter()
        .filter(|l| l.to_ascii_lowercase().contains("error") || l.contains("Uncaught"))
        .collect();
    assert!(bad.is_empty(), "errors on the console: {bad:#?}");
    assert_eq!(status_attr(&dom, "state"), "ready", "console: {console:#?}");
    assert_eq!(
        status_attr(&dom, "errors"),
        "0",
        "{}",
        status_attr(&dom, "error-text")
    );
    // Every visual drawn, the mesh among them.
    assert_eq!(
        status_attr(&dom, "visuals"),
        scene.counts.visuals.to_string()
    );
    assert_eq!(status_attr(&dom, "links"), scene.counts.links.to_string());
    assert_eq!(status_attr(&dom, "contacts"), "3");
}

#[test]
fn names_that_look_like_markup_are_shown_as_text_in_headless_chromium() {
    let Some(chrome) = chromium() else {
        eprintln!(
            "SKIPPED names_that_look_like_markup_are_shown_as_text_in_headless_chromium: no \
             chromium on PATH (apt-get install chromium, as .ci/run does, or set GRASPWELL_CHROMIUM)"
        );
        return;
    };
    // A direction's name is the user's text, embedded in the page's JSON and legend.
    let dir = Scratch::new("markup");
    let hostile = "</script><!--<script>window.graspwellErrors.push('injected')</script>";
    let text = std::fs::read_to_string(root().join("examples/paper_table1.toml"))
        .unwrap()
        .replace(
            "../robots/",
            &format!("{}/", root().join("robots").display()),
        )
        .replacen("name = \"(-s, 0, s)\"", &format!("name = \"{hostile}\""), 1);
    assert!(text.contains(hostile));
    let scen = dir.0.join("markup.toml");
    std::fs::write(&scen, text).unwrap();
    let page = dir.0.join("markup.html");
    let svg = dir.0.join("markup.svg");
    // The named direction is shown by request: it ties with its mirror image (s, 0, s)
    // as the weakest, and which of two equal alpha_max comes first is round-off.
    let o = Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .arg("show")
        .arg(&scen)
        .args(["--direction", "4"])
        .arg("--out")
        .arg(&page)
        .arg("--svg")
        .arg(&svg)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (dom, log) = browse(&chrome, &dir.0, &page, &["--dump-dom".into()]);
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert_eq!(status_attr(&dom, "state"), "ready", "console: {console:#?}");
    assert_eq!(
        status_attr(&dom, "errors"),
        "0",
        "{}",
        status_attr(&dom, "error-text")
    );
    // The name is text in the legend (the shown direction, the weakest, is that one).
    let shown = "&lt;/script&gt;&lt;!--&lt;script&gt;window.graspwellErrors.push('injected')&lt;/script&gt;";
    assert!(
        dom.contains(shown),
        "the legend does not show the name as text"
    );
    // And in the SVG, which stays well-formed: the name is escaped there too.
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(!svg.contains(hostile));
    assert!(svg.contains("&lt;/script&gt;&lt;!--&lt;script&gt;"));
}

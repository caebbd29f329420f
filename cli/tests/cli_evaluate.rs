//! The real `graspwell` binary on the stability analysis: `graspwell evaluate` (the
//! paper's Table 1, as text and JSON, continuation and linear mode) and `graspwell
//! sweep` (alpha_max against a parameter as CSV and SVG, the paper's Figure 4), good
//! input and the bad input of issue 3.
//!
//! The numbers are compared with the library called directly on the same scenario
//! (`load_scenario` + `evaluate_table` / `sweep`): that checks the command line's
//! plumbing (arguments, modes, columns, JSON precision, file output), while the
//! analysis itself is checked against independent results in tests/analysis_paper.rs
//! and tests/analysis_block.rs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

#[path = "../../tests/support/exact_json.rs"]
mod exact_json;
use exact_json::{exact_json, num};
use graspwell::analysis::{AlphaMax, label};
use graspwell::io::{Scenario, load_scenario};
use graspwell::study::{SweepParam, Table, evaluate_table, sweep};
use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn table1() -> PathBuf {
    root().join("examples/paper_table1.toml")
}

fn fig4() -> PathBuf {
    root().join("examples/paper_fig4.toml")
}

fn rigid_rod() -> PathBuf {
    root().join("tests/fixtures/cli_evaluate/rigid_rod.toml")
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .args(args)
        .output()
        .expect("cannot start the graspwell binary")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Run, expect success, return (stdout, stderr).
fn run_ok(args: &[&str]) -> (String, String) {
    let o = run(args);
    assert!(
        o.status.success(),
        "graspwell {args:?} failed ({:?}):\n{}",
        o.status.code(),
        stderr(&o)
    );
    let err = stderr(&o);
    assert!(!err.contains("panicked"), "graspwell {args:?}:\n{err}");
    (stdout(&o), err)
}

/// Run, expect success, parse stdout as JSON with every number kept as its exact text
/// (see [`exact_json`]).
fn run_json(args: &[&str]) -> Value {
    exact_json(&run_ok(args).0)
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(num)
        .collect()
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| {
            x.as_str()
                .unwrap_or_else(|| panic!("not a string: {x}"))
                .into()
        })
        .collect()
}

/// Run, expect a bad-input failure: exit code 2, an `error:` message on stderr that
/// contains every string of `expect` (the file or "command line", the field, what is
/// wrong), no panic, nothing on stdout.
fn run_bad(args: &[&str], expect: &[&str]) -> String {
    let o = run(args);
    let err = stderr(&o);
    assert_eq!(
        o.status.code(),
        Some(2),
        "graspwell {args:?}: expected exit code 2, stderr:\n{err}"
    );
    assert!(
        !err.contains("panicked"),
        "graspwell {args:?} panicked:\n{err}"
    );
    assert!(
        err.starts_with("error: "),
        "graspwell {args:?}: stderr should start with 'error: ':\n{err}"
    );
    for e in expect {
        assert!(
            err.contains(e),
            "graspwell {args:?}: stderr should contain {e:?}:\n{err}"
        );
    }
    assert!(
        o.stdout.is_empty(),
        "graspwell {args:?}: nothing on stdout after an error, got:\n{}",
        stdout(&o)
    );
    err
}

/// A scratch folder, unique to this process and call, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "graspwell-cli-evaluate-{}-{}-{name}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }

    fn write(&self, file: &str, text: &str) -> PathBuf {
        let p = self.path(file);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// Write `file`: examples/paper_table1.toml with its hand path made absolute and
    /// one edit, `old` (which must occur exactly once) replaced by `new`.
    fn table1_variant(&self, file: &str, old: &str, new: &str) -> PathBuf {
        let text = table1_text();
        assert_eq!(
            text.matches(old).count(),
            1,
            "{old:?} must occur exactly once in examples/paper_table1.toml"
        );
        self.write(file, &text.replacen(old, new, 1))
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const HAND_LINE: &str = "hand = \"../robots/paper_hand.toml\"";

/// examples/paper_table1.toml with the hand path (relative to the example) replaced by
/// the absolute path of robots/paper_hand.toml, so that the text can live anywhere.
fn table1_text() -> String {
    let text = std::fs::read_to_string(table1()).unwrap();
    assert_eq!(
        text.matches(HAND_LINE).count(),
        1,
        "the example's hand line"
    );
    let hand = root().join("robots/paper_hand.toml");
    // A TOML literal string: no escapes, whatever the path holds.
    text.replacen(HAND_LINE, &format!("hand = '{}'", hand.display()), 1)
}

/// The library's table for a scenario file, in continuation or linear mode.
fn library_table(path: &Path, linear: bool) -> (Scenario, Table) {
    let mut sc = load_scenario(path).expect("the scenario loads");
    sc.linear = linear;
    let t = evaluate_table(&sc).expect("the library evaluates the scenario");
    (sc, t)
}

fn binding_label(sc: &Scenario, r: &AlphaMax) -> String {
    label(&r.binding, &sc.hand.model, &sc.fingers)
}

/// The cells of a table row after its direction name: `alpha (binding)` each, the
/// binding possibly with nested parentheses ("friction at contact 2 (f3)").
fn parse_cells(mut rest: &str) -> Vec<(String, String)> {
    let mut cells = Vec::new();
    loop {
        rest = rest.trim_start();
        if rest.is_empty() {
            return cells;
        }
        let (number, tail) = rest
            .split_once(' ')
            .unwrap_or_else(|| panic!("a cell is 'alpha (binding)': {rest:?}"));
        let tail = tail.trim_start();
        assert!(
            tail.starts_with('('),
            "a cell is 'alpha (binding)': {rest:?}"
        );
        let mut depth = 0;
        let end = tail
            .char_indices()
            .find(|&(_, c)| {
                depth += match c {
                    '(' => 1,
                    ')' => -1,
                    _ => 0,
                };
                depth == 0
            })
            .map(|(i, _)| i)
            .unwrap_or_else(|| panic!("unbalanced parentheses: {tail:?}"));
        cells.push((number.to_string(), tail[1..end].to_string()));
        rest = &tail[end + 1..];
    }
}

/// Check the text table of `graspwell evaluate` against the library's table: a row per
/// direction, a column per variant, each cell alpha_max (3 decimals) and the binding.
fn check_text_table(out: &str, sc: &Scenario, t: &Table) {
    // The table, then the executable grasp of each variant (checked by
    // check_text_grasps).
    let lines: Vec<&str> = out
        .lines()
        .take_while(|l| !l.starts_with("executable grasp"))
        .collect();
    assert_eq!(
        lines.len(),
        3 + t.directions.len(),
        "two header lines, the column header, a row per direction:\n{out}"
    );
    let header = lines[2];
    assert!(header.starts_with("direction"), "{out}");
    let mut at = 0;
    for v in &t.variants {
        let i = header[at..]
            .find(v.as_str())
            .unwrap_or_else(|| panic!("column {v:?} in order in the header:\n{out}"));
        at += i + v.len();
    }
    for (r, (line, d)) in lines[3..].iter().zip(&t.directions).enumerate() {
        let rest = line
            .strip_prefix(d.as_str())
            .unwrap_or_else(|| panic!("row {r} starts with direction {d:?}:\n{out}"));
        let cells = parse_cells(rest);
        assert_eq!(cells.len(), t.variants.len(), "row {d}:\n{out}");
        for (c, (number, binding)) in cells.iter().enumerate() {
            let lib = &t.cells[r][c];
            let v: f64 = number
                .parse()
                .unwrap_or_else(|_| panic!("row {d} column {c}: {number:?} is not a number"));
            assert!(v.is_finite() && v > 0.0, "row {d} column {c}: {v}");
            assert_eq!(
                number,
                &format!("{:.3}", lib.alpha_max),
                "row {d} column {c}"
            );
            assert_eq!(binding, &binding_label(sc, lib), "row {d} column {c}");
        }
    }
}

/// Check the executable grasps after the table: one block per variant, each joint's
/// q at contact, after the preload, q_ref and tau, each contact's point, normal and
/// force in W, as the library's report has them (6 and 4 decimals).
fn check_text_grasps(out: &str, t: &Table) {
    let blocks: Vec<&str> = out.split("executable grasp (").skip(1).collect();
    assert_eq!(
        blocks.len(),
        t.variants.len(),
        "a block per variant:\n{out}"
    );
    let f = |v: f64, d: usize| {
        let s = format!("{v:.d$}");
        if s.trim_start_matches('-')
            .bytes()
            .all(|b| b == b'0' || b == b'.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    };
    for ((block, v), g) in blocks.iter().zip(&t.variants).zip(&t.grasps) {
        assert!(block.starts_with(v.as_str()), "{block}");
        let p = g.x_wo.position;
        assert!(
            block.contains(&format!(
                "X_WO p = ({}, {}, {}) m",
                f(p[0], 6),
                f(p[1], 6),
                f(p[2], 6)
            )),
            "{block}"
        );
        for j in &g.joints {
            let row = block
                .lines()
                .find(|l| l.split_whitespace().next() == Some(j.name.as_str()))
                .unwrap_or_else(|| panic!("a row for joint {}:\n{block}", j.name));
            let cols: Vec<&str> = row.split_whitespace().skip(1).collect();
            assert_eq!(
                cols,
                [
                    f(j.q_contact, 6),
                    f(j.q_preload, 6),
                    f(j.q_ref, 6),
                    f(j.tau, 4)
                ],
                "joint {}",
                j.name
            );
        }
        for (i, c) in g.contacts.iter().enumerate() {
            let v3 =
                |a: [f64; 3], d: usize| format!("({}, {}, {})", f(a[0], d), f(a[1], d), f(a[2], d));
            let want = format!(
                "contact {i} ({}): p_WC = {} m, normal {}, force {} N in W",
                c.finger,
                v3(c.p_wc, 6),
                v3(c.normal_wc, 4),
                v3(c.force_w, 4)
            );
            assert!(block.contains(&want), "{want} in\n{block}");
        }
    }
}

/// Check the JSON of `graspwell evaluate --json` against the library's table, every
/// number bit for bit, and that each cell carries the state at the limit.
fn check_json_table(json: &Value, sc: &Scenario, t: &Table, mode: &str) {
    assert_eq!(json["format"], "graspwell.evaluate");
    assert_eq!(
        json["version"],
        graspwell::report::FORMAT_VERSION.to_string()
    );
    // The executable grasps are the library's reports, bit for bit.
    assert_eq!(
        json["grasps"],
        exact_json(&serde_json::to_string(&t.grasps).unwrap())
    );
    assert_eq!(json["mode"], mode);
    assert_eq!(json["scenario"], sc.path.display().to_string());
    assert_eq!(num(&json["lambda"]).to_bits(), sc.squeeze.lambda.to_bits());
    assert_eq!(strings(&json["directions"]), t.directions);
    assert_eq!(strings(&json["variants"]), t.variants);
    let rows = json["cells"].as_array().expect("cells");
    assert_eq!(rows.len(), t.directions.len());
    let nq = sc.hand.model.nq();
    for (r, row) in rows.iter().enumerate() {
        let row = row.as_array().expect("a row of cells");
        assert_eq!(row.len(), t.variants.len());
        for (c, cell) in row.iter().enumerate() {
            let lib = &t.cells[r][c];
            let at = format!("cell [{r}][{c}] ({}, {})", t.directions[r], t.variants[c]);
            assert_eq!(
                num(&cell["alpha_max"]).to_bits(),
                lib.alpha_max.to_bits(),
                "{at}: alpha_max {} vs the library's {}",
                num(&cell["alpha_max"]),
                lib.alpha_max
            );
            assert_eq!(cell["binding_label"], binding_label(sc, lib), "{at}");
            // The limit state is there, with the documented shapes.
            let limit = &cell["limit"];
            let f_c = limit["f_c"].as_array().expect("limit.f_c");
            assert_eq!(f_c.len(), sc.fingers.len(), "{at}: a force per contact");
            for f in f_c {
                let f = floats(f);
                assert_eq!(f.len(), 3, "{at}");
                assert!(f.iter().all(|x| x.is_finite()), "{at}: {f:?}");
            }
            let q = floats(&limit["q"]);
            assert_eq!(q.len(), nq, "{at}: q has every joint variable");
            assert!(q.iter().all(|x| x.is_finite()), "{at}: {q:?}");
            for key in ["energy", "work", "max_residual", "max_residual_rel"] {
                let v = num(&limit[key]);
                assert!(v.is_finite() && v >= 0.0, "{at}: limit.{key} = {v}");
            }
            // A bent beam stores energy; the load does work on the object it moves.
            assert!(num(&limit["energy"]) > 0.0, "{at}");
            assert!(num(&limit["work"]) > 0.0, "{at}");
            // Everything else (binding, active set, limit state, step counts) equals
            // the library's, bit for bit.
            let mut cli = cell.clone();
            cli.as_object_mut().unwrap().remove("binding_label");
            let lib_json = exact_json(&serde_json::to_string(lib).unwrap());
            assert_eq!(cli, lib_json, "{at}: the cell equals the library's result");
        }
    }
    let pre = json["preload_forces"].as_array().expect("preload_forces");
    assert_eq!(pre.len(), t.variants.len());
    for (c, (col, lib)) in pre.iter().zip(&t.preload_forces).enumerate() {
        let col = col.as_array().unwrap();
        assert_eq!(col.len(), lib.len(), "preload of column {c}");
        for (f, l) in col.iter().zip(lib) {
            let bits: Vec<u64> = floats(f).iter().map(|x| x.to_bits()).collect();
            let lib_bits: Vec<u64> = l.iter().map(|x| x.to_bits()).collect();
            assert_eq!(bits, lib_bits, "preload of column {c}");
        }
    }
}

// ---------------------------------------------------------------- evaluate

#[test]
fn evaluate_table1_prints_a_row_per_direction_and_a_column_per_modulus() {
    let path = table1();
    let (sc, t) = library_table(&path, false);
    assert_eq!(t.directions.len(), 6, "the six directions of eq. 26");
    assert_eq!(t.variants, ["E = 15 GPa", "E = 69 GPa"]);
    let (out, _) = run_ok(&["evaluate", s(&path)]);
    assert!(out.starts_with(s(&path)), "names the scenario:\n{out}");
    assert!(out.contains("continuation"), "names the mode:\n{out}");
    check_text_table(&out, &sc, &t);
    check_text_grasps(&out, &t);
}

#[test]
fn evaluate_json_equals_the_library_bit_for_bit() {
    let path = table1();
    let (sc, t) = library_table(&path, false);
    let json = run_json(&["evaluate", s(&path), "--json"]);
    check_json_table(&json, &sc, &t, "continuation");
}

/// The example runs from the repository root with its relative path too (the README's
/// main command), and gives the same table.
#[test]
fn evaluate_runs_from_the_repository_root_with_a_relative_path() {
    let o = Command::new(env!("CARGO_BIN_EXE_graspwell"))
        .current_dir(root())
        .args(["evaluate", "examples/paper_table1.toml", "--json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let json = exact_json(&stdout(&o));
    let (mut sc, t) = library_table(&table1(), false);
    sc.path = PathBuf::from("examples/paper_table1.toml");
    check_json_table(&json, &sc, &t, "continuation");
}

#[test]
fn evaluate_linear_gives_the_closed_form_values() {
    let path = table1();
    let (sc, t) = library_table(&path, true);
    let json = run_json(&["evaluate", s(&path), "--json", "--linear"]);
    check_json_table(&json, &sc, &t, "linear");
    let (out, _) = run_ok(&["evaluate", s(&path), "--linear"]);
    assert!(out.contains("linear mode"), "names the mode:\n{out}");
    check_text_table(&out, &sc, &t);
    check_text_grasps(&out, &t);
    // The flag does switch the mode: the geometry updates move alpha_max.
    let (_, cont) = library_table(&path, false);
    let differ = t
        .cells
        .iter()
        .flatten()
        .zip(cont.cells.iter().flatten())
        .any(|(a, b)| a.alpha_max != b.alpha_max);
    assert!(differ, "linear mode equals the continuation everywhere");
    // `mode = "linear"` in the file is the same as --linear.
    let scratch = Scratch::new("linear");
    let p = scratch.table1_variant(
        "linear.toml",
        "mode = \"continuation\"",
        "mode = \"linear\"",
    );
    let (sc, t) = library_table(&p, true);
    check_json_table(&run_json(&["evaluate", s(&p), "--json"]), &sc, &t, "linear");
}

#[test]
fn evaluate_a_rigid_object_gives_one_column() {
    let path = rigid_rod();
    let (sc, t) = library_table(&path, false);
    assert_eq!(t.variants, ["rigid"]);
    let (out, _) = run_ok(&["evaluate", s(&path)]);
    check_text_table(&out, &sc, &t);
    check_text_grasps(&out, &t);
}

// ---------------------------------------------------------------- sweep

const E_FROM: &str = "1.5e10";
const E_TO: &str = "5e10";
/// The 5 evenly spaced values from 1.5e10 to 5e10 (exact in binary).
const E_VALUES: [f64; 5] = [1.5e10, 2.375e10, 3.25e10, 4.125e10, 5e10];

fn sweep_args<'a>(path: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        path,
        "--param",
        "young_modulus",
        "--from",
        E_FROM,
        "--to",
        E_TO,
        "--steps",
        "5",
    ];
    a.extend_from_slice(extra);
    a
}

/// Check the sweep CSV: a header, then a row per value, the value first, then per
/// direction alpha_max (equal to the library's to the 13 printed digits) and binding.
fn check_sweep_csv(csv: &str, path: &Path) {
    let sc = load_scenario(path).unwrap();
    let lib = sweep(&sc, SweepParam::YoungModulus, &E_VALUES).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines.len(),
        1 + E_VALUES.len(),
        "a header and 5 rows:\n{csv}"
    );
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(header.len(), 1 + 2 * sc.directions.len(), "{csv}");
    assert_eq!(header[0], "young_modulus_Pa", "{csv}");
    for (k, d) in sc.directions.iter().enumerate() {
        let name = d.name.replace(',', ";");
        assert_eq!(header[1 + 2 * k], format!("alpha_max {name}"), "{csv}");
        assert_eq!(header[2 + 2 * k], format!("binding {name}"), "{csv}");
    }
    for (i, (line, point)) in lines[1..].iter().zip(&lib).enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), header.len(), "row {i}: {line}");
        let v: f64 = f[0].parse().unwrap_or_else(|_| panic!("row {i}: {line}"));
        assert_eq!(v, E_VALUES[i], "row {i}: the values are evenly spaced");
        for (k, r) in point.results.iter().enumerate() {
            let a: f64 = f[1 + 2 * k]
                .parse()
                .unwrap_or_else(|_| panic!("row {i}: {line}"));
            assert!(
                (a - r.alpha_max).abs() <= 1e-12 * r.alpha_max.abs(),
                "row {i} direction {k}: {a} vs the library's {}",
                r.alpha_max
            );
            assert_eq!(
                f[2 + 2 * k],
                binding_label(&sc, r).replace(',', ";"),
                "row {i}"
            );
        }
    }
}

#[test]
fn sweep_prints_csv_with_a_header_and_a_row_per_value() {
    let path = fig4();
    let (out, _) = run_ok(&sweep_args(s(&path), &[]));
    check_sweep_csv(&out, &path);
}

#[test]
fn sweep_writes_csv_and_svg_files_and_nothing_to_stdout() {
    let path = fig4();
    let scratch = Scratch::new("sweep");
    let (csv, svg) = (scratch.path("fig4.csv"), scratch.path("fig4.svg"));
    let (out, err) = run_ok(&sweep_args(
        s(&path),
        &["--csv", s(&csv), "--plot", s(&svg)],
    ));
    assert!(out.is_empty(), "nothing on stdout with --csv:\n{out}");
    assert!(err.contains(s(&csv)) && err.contains(s(&svg)), "{err}");
    let csv_text = std::fs::read_to_string(&csv).expect("the CSV file is written");
    check_sweep_csv(&csv_text, &path);
    let svg_text = std::fs::read_to_string(&svg).expect("the SVG file is written");
    assert!(svg_text.starts_with("<svg"), "{}", &svg_text[..100]);
    assert!(
        svg_text.contains("<path") || svg_text.contains("<polyline"),
        "the plot has a line"
    );
    assert!(svg_text.trim_end().ends_with("</svg>"), "a complete SVG");
    // Written atomically: no temporary file is left beside them.
    let mut names: Vec<String> = std::fs::read_dir(&scratch.0)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["fig4.csv", "fig4.svg"]);
    // With --plot alone the CSV goes to stdout.
    let svg2 = scratch.path("only.svg");
    let (out, _) = run_ok(&sweep_args(s(&path), &["--plot", s(&svg2)]));
    check_sweep_csv(&out, &path);
    assert!(std::fs::read_to_string(&svg2).unwrap().starts_with("<svg"));
}

// ---------------------------------------------------------------- bad input

/// A bad scenario fails the same way under `evaluate` and `sweep`.
fn bad_scenario(path: &Path, expect: &[&str]) {
    let p = s(path);
    let mut all = vec![p];
    all.extend_from_slice(expect);
    run_bad(&["evaluate", p], &all);
    run_bad(&["evaluate", p, "--json"], &all);
    run_bad(&sweep_args(p, &[]), &all);
}

/// examples/paper_table1.toml with one edit must fail naming the file, `expect`.
fn bad_edit(name: &str, old: &str, new: &str, expect: &[&str]) {
    let scratch = Scratch::new(name);
    let p = scratch.table1_variant(&format!("{name}.toml"), old, new);
    bad_scenario(&p, expect);
}

const AXIAL_FORCE: &str = "force = [-1.0, 0.0, 0.0]"; // direction[2]
const MODULI: &str = "young_modulus = [15.0e9, 69.0e9]";
const DIAMETER: &str = "diameter = 0.01 ";

#[test]
fn the_unedited_table1_text_is_good_input() {
    // So that each bad case below fails for its one edit only.
    let scratch = Scratch::new("good");
    let p = scratch.write("good.toml", &table1_text());
    run_ok(&["evaluate", s(&p)]);
}

#[test]
fn bad_zero_norm_direction() {
    bad_edit(
        "dir_zero",
        AXIAL_FORCE,
        "force = [0.0, 0.0, 0.0]",
        &["direction[2]", "zero"],
    );
    bad_edit(
        "wrench_zero",
        AXIAL_FORCE,
        "wrench = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        &["direction[2]", "zero"],
    );
}

#[test]
fn bad_non_finite_direction() {
    for (name, force) in [
        ("dir_nan", "force = [nan, 0.0, 0.0]"),
        ("dir_inf", "force = [-1.0, inf, 0.0]"),
        ("dir_minus_inf", "force = [-1.0, 0.0, -inf]"),
    ] {
        bad_edit(name, AXIAL_FORCE, force, &["direction[2]", "non-finite"]);
    }
}

#[test]
fn bad_young_modulus_not_positive() {
    bad_edit(
        "e_zero",
        MODULI,
        "young_modulus = [15.0e9, 0.0]",
        &["object.young_modulus[1]", "> 0"],
    );
    bad_edit(
        "e_negative",
        MODULI,
        "young_modulus = [-15.0e9, 69.0e9]",
        &["object.young_modulus[0]", "> 0"],
    );
    bad_edit(
        "e_nan",
        MODULI,
        "young_modulus = nan",
        &["object.young_modulus[0]", "finite"],
    );
}

#[test]
fn bad_diameter_not_positive() {
    for (name, d) in [
        ("d_zero", "diameter = 0.0 "),
        ("d_negative", "diameter = -0.01 "),
        ("d_inf", "diameter = inf "),
    ] {
        bad_edit(name, DIAMETER, d, &["object.diameter", "> 0"]);
    }
}

#[test]
fn bad_contact_off_the_beam() {
    // The beam is 0.3 m long: |x| <= 0.15 m.
    bad_edit(
        "x_off",
        "finger = \"f3\"\nx = 0.1",
        "finger = \"f3\"\nx = 0.2",
        &["contact[2].x", "off the beam"],
    );
    bad_edit(
        "x_just_past_the_end",
        "finger = \"f2\"\nx = -0.1",
        "finger = \"f2\"\nx = -0.1501",
        &["contact[1].x", "off the beam"],
    );
    // Not on the surface either: the axis is not a side.
    bad_edit(
        "side_axis",
        "side = \"+y\"",
        "side = \"+x\"",
        &["contact[0].side", "+x"],
    );
}

#[test]
fn bad_unknown_material() {
    bad_edit(
        "material",
        MODULI,
        "material = [\"wood\", \"unobtainium\"]",
        &["object.material[1]", "unobtainium", "wood"],
    );
}

#[test]
fn bad_energy_limit_not_positive() {
    for (name, v) in [
        ("e_max_zero", "0.0"),
        ("e_max_negative", "-1.0"),
        ("e_max_nan", "nan"),
    ] {
        bad_edit(
            name,
            DIAMETER,
            &format!("e_max = {v}\n{DIAMETER}"),
            &["object.e_max", "> 0"],
        );
    }
}

#[test]
fn bad_squeeze_pattern_with_no_push() {
    for (name, p) in [
        (
            "pattern_pulls",
            "[0.0, 0.0, -1.0, 0.0, 0.0, -0.5, 0.0, 0.0, -0.5]",
        ),
        (
            "pattern_zero",
            "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
        ),
    ] {
        bad_edit(
            name,
            "lambda = 20.0 ",
            &format!("pattern = {p}\nlambda = 20.0 "),
            &["squeeze.pattern", "push"],
        );
    }
}

#[test]
fn bad_unreachable_contact() {
    // The beam 1 m above the palm: the fingers are about 0.115 m long.
    bad_edit(
        "unreachable",
        "position = [0.0, 0.0, 0.09]",
        "position = [0.0, 0.0, 1.0]",
        &["contact[", "object.position", "unreachable"],
    );
}

/// Issue 3 also lists a singular finger configuration: the construction of
/// tests/analysis_paper.rs (a 2 mm beam at p_WO = (0, 0, 0.015), the supports at
/// x = -+0.08, which puts every pad centre on its finger's abduction axis). It takes four
/// edits of the Table 1 text, not one.
#[test]
fn bad_singular_finger_configuration() {
    let scratch = Scratch::new("singular");
    let mut text = table1_text();
    for (a, b) in [
        (
            "position = [0.0, 0.0, 0.09]",
            "position = [0.0, 0.0, 0.015]",
        ),
        (DIAMETER, "diameter = 0.002 "),
        ("finger = \"f2\"\nx = -0.1", "finger = \"f2\"\nx = -0.08"),
        ("finger = \"f3\"\nx = 0.1", "finger = \"f3\"\nx = 0.08"),
    ] {
        assert_eq!(text.matches(a).count(), 1, "{a:?}");
        text = text.replacen(a, b, 1);
    }
    let p = scratch.write("singular.toml", &text);
    bad_scenario(&p, &["contact[", "singular"]);
}

#[test]
fn bad_unknown_finger() {
    bad_edit(
        "finger",
        "finger = \"f3\"",
        "finger = \"f9\"",
        &["contact[2].finger", "f9", "f1"],
    );
}

#[test]
fn bad_unknown_field() {
    bad_edit(
        "typo",
        "alpha_cap = 1000.0",
        "alpha_capp = 1000.0",
        &["unknown field", "alpha_capp", "analysis"],
    );
    bad_edit(
        "typo_object",
        "diameter = 0.01 ",
        "diametre = 0.01 ",
        &["unknown field", "diametre", "object"],
    );
}

#[test]
fn bad_no_direction() {
    let scratch = Scratch::new("nodir");
    let text = table1_text();
    let cut = text.find("[[direction]]").unwrap();
    let p = scratch.write("nodir.toml", &text[..cut]);
    bad_scenario(&p, &["direction"]);
}

#[test]
fn bad_missing_scenario_file() {
    let scratch = Scratch::new("noscenario");
    let p = scratch.path("nothere.toml");
    bad_scenario(&p, &["cannot read file", "No such file"]);
}

/// The hand file a scenario names is missing: like a hand file's missing URDF
/// (tests/cli_hand.rs), the message names the scenario file and its `hand` field, and
/// the missing file.
#[test]
fn bad_missing_hand_file() {
    let scratch = Scratch::new("nohand");
    let gone = scratch.path("gone.toml");
    let p = scratch.write(
        "s.toml",
        &table1_text().replacen(
            &format!(
                "hand = '{}'",
                root().join("robots/paper_hand.toml").display()
            ),
            &format!("hand = '{}'", gone.display()),
            1,
        ),
    );
    bad_scenario(&p, &[": hand:", s(&gone), "cannot read"]);
}

#[test]
fn bad_sweep_arguments() {
    let path = fig4();
    let p = s(&path);
    let scratch = Scratch::new("badsweep");
    let (csv, svg) = (scratch.path("x.csv"), scratch.path("x.svg"));
    let sweep_with = |from: &str, to: &str, steps: &str, param: &str| -> Vec<String> {
        [
            "sweep",
            p,
            "--param",
            param,
            "--from",
            from,
            "--to",
            to,
            "--steps",
            steps,
            "--csv",
            s(&csv),
            "--plot",
            s(&svg),
        ]
        .iter()
        .map(|a| a.to_string())
        .collect()
    };
    let bad = |args: Vec<String>, expect: &[&str]| {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        run_bad(&args, expect);
        assert!(!csv.exists() && !svg.exists(), "no output file on an error");
    };
    let ym = "young_modulus";
    bad(
        sweep_with(E_FROM, E_TO, "1", ym),
        &["command line", "--steps", "at least 2"],
    );
    bad(
        sweep_with(E_FROM, E_TO, "0", ym),
        &["command line", "--steps", "at least 2"],
    );
    bad(
        sweep_with(E_TO, E_FROM, "5", ym),
        &["command line", "--from", "--to", "inverted"],
    );
    bad(
        sweep_with(E_FROM, E_TO, "5", "youngs_modulus"),
        &["command line", "--param", "youngs_modulus", "young_modulus"],
    );
    bad(
        sweep_with(E_FROM, "inf", "5", ym),
        &["command line", "--to", "finite"],
    );
    bad(
        sweep_with("-1e10", E_TO, "5", ym),
        &["command line", "--from", "> 0"],
    );
    // A non-numeric value is clap's usage error (exit code 2): it names the argument
    // and the value, in clap's words ("invalid value 'abc' for '--from <FROM>'").
    bad(sweep_with("abc", E_TO, "5", ym), &["--from", "'abc'"]);
    bad(sweep_with(E_FROM, E_TO, "five", ym), &["--steps", "'five'"]);
}

#[test]
fn bad_sweep_young_modulus_on_a_rigid_object() {
    let path = rigid_rod();
    let p = s(&path);
    // The scenario itself is good: the other parameters sweep it.
    let (out, _) = run_ok(&[
        "sweep", p, "--param", "lambda", "--from", "10", "--to", "30", "--steps", "3",
    ]);
    assert_eq!(out.lines().count(), 4, "{out}");
    run_bad(
        &[
            "sweep",
            p,
            "--param",
            "young_modulus",
            "--from",
            E_FROM,
            "--to",
            E_TO,
            "--steps",
            "5",
        ],
        &["command line", "--param", "young_modulus", "beam"],
    );
}

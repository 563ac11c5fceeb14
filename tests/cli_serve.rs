//! `swabplan serve`: sessions driven through pipes as a controller would. Two planned sessions
//! (the clinic plan is the slow part, so each plans once): one with head updates queued while
//! planning (only the newest is decided), the gate, 1,000 fuzzed lines (each an error answer,
//! the service still answering after them) and an abort; one with a hold, its resumption along
//! the same path and a force abort from the hold. Then requests before any plan, the exit
//! statuses, and every answer received checked against `swabplan schema serve`.

mod support;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::Receiver;
use std::time::Duration;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

use support::{swabplan, temp_dir};

const SCENE: &str = "scenes/clinic.yaml";

/// A running `swabplan serve`.
struct Serve {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<String>,
    answers: Vec<Value>,
}

impl Serve {
    fn start(out: &Path) -> Self {
        Self::start_with(out, &[])
    }

    /// A service with `extra` options that has planned the task and confirmed its gate: the
    /// plan runs.
    fn running(out: &Path, extra: &[&str]) -> Self {
        let mut s = Self::start_with(out, extra);
        s.send(r#"{"type":"plan","id":"p"}"#);
        s.next();
        s.send(r#"{"type":"confirm","id":"c"}"#);
        s.next();
        s
    }

    fn start_with(out: &Path, extra: &[&str]) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_swabplan"))
            .args(["serve", SCENE, "--out"])
            .arg(out)
            .args(extra)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("serve starts");
        let stdin = child.stdin.take();
        let stdout = child.stdout.take().expect("stdout");
        let (send, lines) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            use std::io::BufRead;
            for line in std::io::BufReader::new(stdout).lines() {
                let Ok(line) = line else { return };
                if send.send(line).is_err() {
                    return;
                }
            }
        });
        Self { child, stdin, lines, answers: Vec::new() }
    }

    fn send(&mut self, line: &str) {
        self.send_bytes(line.as_bytes());
    }

    fn send_bytes(&mut self, bytes: &[u8]) {
        let stdin = self.stdin.as_mut().expect("stdin open");
        stdin.write_all(bytes).expect("write");
        stdin.write_all(b"\n").expect("write");
        stdin.flush().expect("flush");
    }

    /// The next answer (waiting for it).
    fn next(&mut self) -> Value {
        let line = self.lines.recv_timeout(Duration::from_secs(900)).expect("an answer line");
        let v: Value = serde_json::from_str(&line).unwrap_or_else(|e| panic!("answer is not JSON ({e}): {line}"));
        assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION, "{line}");
        self.answers.push(v.clone());
        v
    }

    /// The next answer, which must be an error of `kind`.
    fn error(&mut self, kind: &str) -> Value {
        let v = self.next();
        assert_eq!(v["error"]["kind"], json!(kind), "{v}");
        v
    }

    /// Closes stdin, reads the remaining answers and waits for the exit.
    fn finish(mut self) -> (ExitStatus, Vec<Value>) {
        drop(self.stdin.take());
        while let Ok(line) = self.lines.recv_timeout(Duration::from_secs(120)) {
            self.answers.push(serde_json::from_str(&line).expect("JSON"));
        }
        let status = self.child.wait().expect("exit");
        (status, self.answers)
    }
}

/// A schedule CSV: header and rows of cells.
struct Csv {
    rows: Vec<Vec<String>>,
}

impl Csv {
    fn read(path: &str) -> Self {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let rows = text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect();
        Self { rows }
    }
    fn t(&self, i: usize) -> f64 {
        self.rows[i][0].parse().expect("t")
    }
    fn step(&self, i: usize) -> &str {
        &self.rows[i][1]
    }
    /// The numbers of row `i` after `t` and `step`.
    fn values(&self, i: usize) -> Vec<f64> {
        self.rows[i][2..].iter().map(|c| c.parse().expect("number")).collect()
    }
    fn first(&self, step: &str) -> usize {
        (0..self.rows.len()).find(|&i| self.step(i) == step).unwrap_or_else(|| panic!("no `{step}` row"))
    }
    fn row_at(&self, t: f64) -> usize {
        (0..self.rows.len()).min_by(|&a, &b| (self.t(a) - t).abs().total_cmp(&(self.t(b) - t).abs())).expect("rows")
    }
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-6)
}

/// The protocol's schema, from the program.
fn schema() -> Value {
    let out = swabplan(&["schema", "serve"]);
    assert!(out.status.success());
    serde_json::from_slice(&out.stdout).expect("schema JSON")
}

/// The protocol's schema compiled (boon, draft 2020-12): the request and the answer schema.
struct Compiled {
    schemas: boon::Schemas,
    request: boon::SchemaIndex,
    answer: boon::SchemaIndex,
}

impl Compiled {
    fn new() -> Self {
        let url = "urn:swabplan:serve";
        let mut compiler = boon::Compiler::new();
        compiler.set_default_draft(boon::Draft::V2020_12);
        compiler.add_resource(url, schema()).expect("resource");
        let mut schemas = boon::Schemas::new();
        let request = compiler.compile(&format!("{url}#/properties/request"), &mut schemas).expect("compiles");
        let answer = compiler.compile(&format!("{url}#/properties/answer"), &mut schemas).expect("compiles");
        Self { schemas, request, answer }
    }

    fn answer(&self, v: &Value) -> Result<(), String> {
        self.schemas.validate(v, self.answer).map_err(|e| format!("{e:#}"))
    }

    fn request(&self, v: &Value) -> Result<(), String> {
        self.schemas.validate(v, self.request).map_err(|e| format!("{e:#}"))
    }
}

fn check_answers(answers: &[Value]) {
    let compiled = Compiled::new();
    for a in answers {
        compiled.answer(a).unwrap_or_else(|e| panic!("answer does not fit the schema: {e}\n{a}"));
    }
}

#[test]
fn the_schema_refuses_answers_and_requests_it_does_not_describe() {
    let root = schema();
    assert_eq!(root["schema_version"], tasks::SCHEMA_VERSION);
    let c = Compiled::new();
    let ok = json!({"schema_version": 2, "id": 7, "error": {"kind": "invalid_request", "message": "m"}});
    c.answer(&ok).expect("an error answer fits");
    for bad in [
        json!({"schema_version": 2, "error": {"kind": "oops", "message": "m"}}),
        json!({"schema_version": 2, "error": {"kind": "internal", "message": "m"}, "extra": 1}),
        json!({"schema_version": 2, "type": "confirm", "gate": {"t": 1.0, "open": "yes"}, "already_open": false}),
    ] {
        assert!(c.answer(&bad).is_err(), "{bad}");
    }
    c.request(&json!({"type": "abort", "t": 1.5, "id": "a"})).expect("an abort request fits");
    c.request(&json!({"type": "head", "t": 0, "pose": [1, 2, 3, 4, 5, 6], "mouth_opening_mm": 30})).expect("head");
    for bad in [
        json!({"type": "abort", "t": -1}),
        json!({"type": "fly"}),
        json!({"type": "plan", "seed": 1}),
        json!({"type": "head", "t": 0, "pose": [1, 2, 3]}),
    ] {
        assert!(c.request(&bad).is_err(), "{bad}");
    }
}

/// The checks of a plan's answer against its CSV, returning the CSV.
fn check_plan(v: &Value) -> Csv {
    assert_eq!(v["type"], json!("plan"), "{v}");
    let csv = Csv::read(v["out"].as_str().expect("out"));
    assert_eq!(v["rows"].as_u64(), Some(csv.rows.len() as u64));
    assert!((v["duration_s"].as_f64().expect("duration") - csv.t(csv.rows.len() - 1)).abs() < 1e-9);
    // The gate: the last row before the first `insert` row (rows are named by the motion that
    // ends at or after them, so the insert motion starts at the row before its first).
    let gate = v["gate"]["t"].as_f64().expect("gate t");
    assert_eq!(v["gate"]["open"], json!(false));
    let first_insert = csv.first("insert");
    assert!((csv.t(first_insert - 1) - gate).abs() < 1e-9, "gate {gate} vs row {}", csv.t(first_insert - 1));
    assert_eq!(
        v["service"],
        json!({"seed": 0, "latency_ms": tasks::replan::DEFAULT_LATENCY_S * 1e3, "head_speed_mm_s": 30.0})
    );
    csv
}

/// 1,000 request lines that are each invalid: truncated JSON, wrong types, times past the end,
/// NaN and infinite poses, unknown types and fields, huge numbers, empty lines, invalid UTF-8.
fn fuzzed(seed: u64, end: f64) -> Vec<Vec<u8>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let valid = [
        r#"{"type":"plan","id":1}"#.to_string(),
        r#"{"type":"confirm"}"#.to_string(),
        r#"{"type":"abort","t":1.0,"id":"x"}"#.to_string(),
        r#"{"type":"head","t":0.5,"pose":[600,0,1100,0,0,0],"uncertainty":{"position_mm":1,"angle_deg":1}}"#
            .to_string(),
        r#"{"type":"shutdown"}"#.to_string(),
    ];
    let mut lines = Vec::with_capacity(1000);
    for i in 0..1000 {
        let r: f64 = rng.random_range(0.0..1.0);
        let line: Vec<u8> = match i % 10 {
            0 => {
                let v = &valid[rng.random_range(0..valid.len())];
                v.as_bytes()[..rng.random_range(1..v.len())].to_vec()
            }
            1 => [
                r#"{"type":"abort","t":"soon"}"#,
                r#"{"type":"hold","t":[1]}"#,
                r#"{"type":"head","t":0,"pose":"here"}"#,
                r#"{"type":"force","t":1,"force_n":true}"#,
                r#"{"type":5}"#,
                r#"{"type":"plan","id":{"x":1}}"#,
                r#"{"type":"head","t":0,"pose":[1,2,3]}"#,
                r#"{"type":"head","t":0,"pose":[0,0,0,0,0,0],"uncertainty":{"position_mm":"1","angle_deg":1}}"#,
            ][rng.random_range(0..8)]
            .into(),
            2 => {
                let t = end + 1.0 + r * 1000.0;
                // (A well-formed head update past the end is not among them: a newer head update
                // may supersede it before its time is checked; it is tried on its own below.)
                match rng.random_range(0..3) {
                    0 => format!(r#"{{"type":"abort","id":{i},"t":{t}}}"#),
                    1 => format!(r#"{{"type":"hold","id":{i},"t":{t}}}"#),
                    _ => format!(r#"{{"type":"force","id":{i},"t":{t},"force_n":2.5}}"#),
                }
                .into_bytes()
            }
            3 => {
                let bad = ["NaN", "1e999", "-1e999", "Infinity", "-Infinity", "nan"][rng.random_range(0..6)];
                let k = rng.random_range(0..6);
                let pose: Vec<String> =
                    (0..6).map(|j| if j == k { bad.into() } else { format!("{:.1}", r * 10.0) }).collect();
                format!(r#"{{"type":"head","id":"n{i}","t":0.1,"pose":[{}]}}"#, pose.join(",")).into_bytes()
            }
            4 => format!(
                r#"{{"type":"{}","id":{i}}}"#,
                ["fly", "PLAN", "abort_all", "", "headupdate"][rng.random_range(0..5)]
            )
            .into_bytes(),
            5 => [
                format!(r#"{{"type":"abort","id":{i},"t":1e300}}"#),
                format!(r#"{{"type":"hold","id":{i},"t":-{}}}"#, 1.0 + r),
                format!(r#"{{"type":"head","id":{i},"t":0,"pose":[1e12,0,0,0,0,0]}}"#),
                format!(r#"{{"type":"force","id":{i},"t":0.5,"force_n":1e20}}"#),
                r#"{"type":"confirm","id":1e30}"#.to_string(),
                format!(r#"{{"type":"abort","id":{i},"t":1{}}}"#, "0".repeat(400)),
                format!(r#"{{"type":"head","id":{i},"t":0,"pose":[0,0,0,0,0,720]}}"#),
                format!(r#"{{"type":"head","id":{i},"t":0,"pose":[0,0,0,0,0,0],"mouth_opening_mm":0}}"#),
            ][rng.random_range(0..8)]
            .clone()
            .into_bytes(),
            6 => [" ", "", "\t", "   \t "][rng.random_range(0..4)].into(),
            7 => {
                let mut b = br#"{"type":"confirm","id":""#.to_vec();
                let n = rng.random_range(1..5);
                for _ in 0..n {
                    b.push([0xff, 0xfe, 0xc0, 0x80][rng.random_range(0..4)]);
                }
                b.extend_from_slice(br#""}"#);
                b
            }
            8 => [
                format!(r#"{{"type":"plan","id":{i},"seed":3}}"#),
                format!(r#"{{"type":"confirm","id":{i},"t":1}}"#),
                format!(r#"{{"type":"abort","id":{i},"t":0.1,"why":"x"}}"#),
                format!(r#"{{"type":"shutdown","id":{i},"now":true}}"#),
            ][rng.random_range(0..4)]
            .clone()
            .into_bytes(),
            _ => [r#"{"type":"abort"}"#, "[1,2]", "42", r#""plan""#, "null", r#"{"id":3}"#, "{", "}"]
                [rng.random_range(0..8)]
            .into(),
        };
        lines.push(line);
    }
    lines
}

#[test]
fn a_session_coalesces_head_updates_gates_survives_fuzz_and_aborts() {
    let out = temp_dir("cli-serve-gate");
    let mut s = Serve::start(&out);
    // The plan and, written at once while it is planned, three head updates.
    s.send(r#"{"type":"plan","id":"p"}"#);
    // The clinic's head where the scene puts it: `pose · Ry(−pitch_deg)`, so roll 0, pitch −10.
    for id in ["h1", "h2", "h3"] {
        s.send(&format!(r#"{{"type":"head","id":"{id}","t":0.0,"pose":[700,0,1200,0,-10,180]}}"#));
    }
    let plan = s.next();
    assert_eq!(plan["id"], json!("p"));
    let csv = check_plan(&plan);
    assert!(plan["out"].as_str().expect("out").ends_with("0001-plan.csv"));
    let h1 = s.next();
    assert_eq!(
        (h1["id"].clone(), h1["superseded"].clone(), h1["by_line"].clone()),
        (json!("h1"), json!(true), json!(3))
    );
    let h2 = s.next();
    assert_eq!(
        (h2["id"].clone(), h2["superseded"].clone(), h2["by_line"].clone()),
        (json!("h2"), json!(true), json!(4))
    );
    let h3 = s.next();
    assert_eq!(h3["id"], json!("h3"), "only the newest head update is answered as one");
    // The head where the plan was made for, at the tray: the plan goes on, proven 0.5 s ahead.
    assert_eq!(
        (h3["decision"].clone(), h3["certified_until"].clone(), h3["out"].clone()),
        (json!("continue"), json!(0.5), json!(null)),
        "{h3}"
    );
    let gate = plan["gate"]["t"].as_f64().expect("gate");
    let end = plan["duration_s"].as_f64().expect("duration");

    // Before `confirm`, nothing past the gate; at the gate itself, fine (not tried: it aborts).
    s.send(&format!(r#"{{"type":"abort","id":1,"t":{}}}"#, gate + 0.5));
    let refused = s.error("invalid_request");
    assert!(refused["error"]["message"].as_str().expect("message").contains("past the gate"), "{refused}");
    s.send(&format!(r#"{{"type":"hold","id":2,"t":{}}}"#, gate + 0.01));
    s.error("invalid_request");

    // 1,000 fuzzed lines: an error answer each, ids echoed where readable.
    let lines = fuzzed(13, end);
    for l in &lines {
        s.send_bytes(l);
    }
    let mut errors = 0;
    for l in &lines {
        let v = s.next();
        assert!(v.get("error").is_some(), "fuzzed line {:?} answered {v}", String::from_utf8_lossy(l));
        let message = v["error"]["message"].as_str().expect("message");
        assert!(message.starts_with("line "), "{message}");
        errors += 1;
    }
    assert_eq!(errors, 1000);
    // A line that still locates a syntax error: line 1007 (4 + 2 + 1,000 + this one), column 17
    // (the `"` where a `,` or `}` was expected).
    s.send(r#"{"type":"abort" "t":1}"#);
    let v = s.error("invalid_request");
    assert!(v["error"]["message"].as_str().expect("m").starts_with("line 1007, column 17: "), "{v}");

    // A head update past the end of the schedule.
    s.send(&format!(r#"{{"type":"head","id":"late","t":{},"pose":[0,0,0,0,0,0]}}"#, end + 1.0));
    let v = s.error("invalid_request");
    assert!(v["error"]["message"].as_str().expect("m").contains("within the current schedule"), "{v}");

    // Still serving: confirm opens the gate, then an abort in `sample` retreats.
    s.send(r#"{"type":"confirm","id":"c"}"#);
    let c = s.next();
    assert_eq!((c["type"].clone(), c["id"].clone()), (json!("confirm"), json!("c")));
    assert_eq!(c["gate"], json!({"t": gate, "open": true}));
    assert_eq!(c["already_open"], json!(false));
    let (s0, s1) = (csv.first("sample"), (0..csv.rows.len()).rev().find(|&i| csv.step(i) == "sample").expect("sample"));
    let at = csv.t((s0 + s1) / 2);
    s.send(&format!(r#"{{"type":"abort","id":"a","t":{at}}}"#));
    let a = s.next();
    assert_eq!(
        (a["type"].clone(), a["why"].clone(), a["from_hold"].clone()),
        (json!("abort"), json!("requested"), json!(false)),
        "{a}"
    );
    assert_eq!(a["from_step"], json!("sample"));
    assert!(a["out"].as_str().expect("out").ends_with("0002-abort.csv"));
    let retreat = Csv::read(a["out"].as_str().expect("out"));
    assert_eq!(a["rows"].as_u64(), Some(retreat.rows.len() as u64));
    // It continues the plan at `at`: its first row is the plan's row there.
    assert!(close(&retreat.values(0), &csv.values(csv.row_at(at))));
    assert_eq!(retreat.step(retreat.rows.len() - 1), "retreat_park");
    // After the abort, only a new plan.
    s.send(&format!(r#"{{"type":"hold","t":{}}}"#, at));
    let v = s.error("invalid_request");
    assert!(v["error"]["message"].as_str().expect("m").contains("aborted"), "{v}");
    s.send(r#"{"type":"shutdown","id":99}"#);
    let bye = s.next();
    assert_eq!(
        (bye["type"].clone(), bye["id"].clone(), bye["end_of_input"].clone()),
        (json!("shutdown"), json!(99), json!(false))
    );
    let (status, answers) = s.finish();
    assert_eq!(status.code(), Some(0));
    assert_eq!(answers.len(), 4 + 2 + 1000 + 2 + 4, "nothing after shutdown");
    check_answers(&answers);
}

#[test]
fn a_hold_rests_on_the_path_and_resumes_along_it() {
    let out = temp_dir("cli-serve-hold");
    let mut s = Serve::start(&out);
    s.send(r#"{"type":"plan"}"#);
    let plan = s.next();
    let csv = check_plan(&plan);
    let gate = plan["gate"]["t"].as_f64().expect("gate");
    // The middle of the first long run of rows of one step before the gate: moving there.
    let mut i = 0;
    let mid = loop {
        let j = (i..csv.rows.len()).find(|&j| csv.step(j) != csv.step(i)).expect("another step");
        if j - i > 60 && csv.t(j) < gate {
            break (i + j) / 2;
        }
        i = j;
    };
    let at = csv.t(mid);
    s.send(&format!(r#"{{"type":"hold","id":"h","t":{at}}}"#));
    let h = s.next();
    assert_eq!((h["type"].clone(), h["id"].clone(), h["at"].clone()), (json!("hold"), json!("h"), json!(at)), "{h}");
    assert!(h["stop"]["speed_mm_s"].as_f64().expect("speed") > 0.0, "{h}");
    assert!(h["rest_t"].as_f64().expect("rest") > at);
    let held = Csv::read(h["out"].as_str().expect("out"));
    assert!(close(&held.values(0), &csv.values(mid)), "the hold starts at the plan's row");
    let rest = held.values(held.rows.len() - 1);
    s.send(&format!(r#"{{"type":"hold","t":{at}}}"#));
    s.error("invalid_request");

    s.send(r#"{"type":"resume","id":"r"}"#);
    let r = s.next();
    assert_eq!((r["type"].clone(), r["id"].clone()), (json!("resume"), json!("r")), "{r}");
    assert!(r["out"].as_str().expect("out").ends_with("0003-resume.csv"));
    let resumed = Csv::read(r["out"].as_str().expect("out"));
    assert!(close(&resumed.values(0), &rest), "the resumption starts where the hold rests");
    // The rest of the plan from the gate on is the plan's, row for row, and so is its gate.
    let r_gate = r["gate"]["t"].as_f64().expect("gate");
    assert_eq!(r["gate"]["open"], json!(false));
    let (g_plan, g_res) = (csv.row_at(gate), resumed.row_at(r_gate));
    assert!((resumed.t(resumed.first("insert") - 1) - r_gate).abs() < 1e-9);
    assert_eq!(csv.rows.len() - g_plan, resumed.rows.len() - g_res);
    for d in 0..csv.rows.len() - g_plan {
        assert!(close(&csv.values(g_plan + d), &resumed.values(g_res + d)), "row {d} after the gate");
        assert_eq!(csv.step(g_plan + d), resumed.step(g_res + d));
    }
    s.send(r#"{"type":"resume"}"#);
    s.error("invalid_request");

    // Hold again in the resumed schedule, then the force limit: a retreat from the rest.
    let t2 = r_gate / 2.0;
    s.send(&format!(r#"{{"type":"hold","t":{t2}}}"#));
    let h2 = s.next();
    assert_eq!(h2["type"], json!("hold"), "{h2}");
    let rest2 = Csv::read(h2["out"].as_str().expect("out"));
    s.send(r#"{"type":"force","id":"f","t":0,"force_n":3.5}"#);
    let f = s.next();
    assert_eq!(
        (f["type"].clone(), f["why"].clone(), f["force_n"].clone(), f["from_hold"].clone()),
        (json!("force"), json!("force_exceeded"), json!(3.5), json!(true)),
        "{f}"
    );
    let retreat = Csv::read(f["out"].as_str().expect("out"));
    assert!(close(&retreat.values(0), &rest2.values(rest2.rows.len() - 1)), "retreats from where the hold rests");
    let (status, answers) = s.finish();
    assert_eq!(status.code(), Some(0));
    let last = answers.last().expect("answers");
    assert_eq!((last["type"].clone(), last["end_of_input"].clone()), (json!("shutdown"), json!(true)));
    check_answers(&answers);
}

#[test]
fn requests_needing_a_plan_are_refused_before_one_and_the_exit_statuses() {
    let out = temp_dir("cli-serve-idle");
    let mut s = Serve::start(&out);
    for (line, what) in [
        (r#"{"type":"abort","id":1,"t":0}"#, "abort"),
        (r#"{"type":"force","id":2,"t":0,"force_n":1}"#, "force"),
        (r#"{"type":"hold","id":3,"t":0}"#, "hold"),
        (r#"{"type":"confirm","id":4}"#, "confirm"),
    ] {
        s.send(line);
        let v = s.error("invalid_request");
        let m = v["error"]["message"].as_str().expect("message");
        assert!(m.contains(what) && m.contains("send `plan` first"), "{m}");
    }
    s.send(r#"{"type":"resume","id":5}"#);
    s.error("invalid_request");
    s.send(r#"{"type":"head","id":6,"t":0,"pose":[600.5,-3,1100,1.5,-2,180]}"#);
    let h = s.error("not_built");
    assert_eq!(h["id"], json!(6));
    s.send(r#"{"type":"abort","id":7,"t":"x"}"#);
    let v = s.error("invalid_request");
    assert_eq!(v["id"], json!(7));
    // serde_json places a type error at the value's last character: `"x"` is columns 28 to 30.
    assert!(v["error"]["message"].as_str().expect("m").starts_with("line 7, column 30: t: "), "{v}");
    let (status, answers) = s.finish();
    assert_eq!(status.code(), Some(0), "end of input ends the session");
    assert_eq!(answers.len(), 8);
    check_answers(&answers);
    assert_eq!(std::fs::read_dir(&out).expect("out").count(), 0, "nothing written without a plan");

    // A bad scene at start: 2, with the file's position; a missing --out: 2.
    let dir = temp_dir("cli-serve-bad");
    let bad: PathBuf = dir.join("bad.yaml");
    std::fs::write(&bad, "robot: [\n").expect("write");
    let o = swabplan(&["serve", bad.to_str().expect("path"), "--out", dir.to_str().expect("path")]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.yaml"));
    let o = swabplan(&["serve", SCENE]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn the_same_requests_give_the_same_answers_and_files() {
    let run = |tag: &str| {
        let out = temp_dir(&format!("cli-serve-same-{tag}"));
        let mut s = Serve::start(&out);
        for line in [
            r#"{"type":"plan","id":1}"#,
            r#"{"type":"hold","id":2,"t":1.5}"#,
            r#"{"type":"resume","id":3}"#,
            r#"{"type":"confirm","id":4}"#,
            r#"{"type":"abort","id":5,"t":20.0}"#,
        ] {
            s.send(line);
        }
        let (status, answers) = s.finish();
        assert_eq!(status.code(), Some(0));
        let text: Vec<String> =
            answers.iter().map(|a| a.to_string().replace(out.to_str().expect("path"), "OUT")).collect();
        let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&out)
            .expect("out")
            .map(|e| {
                let p = e.expect("entry").path();
                (p.file_name().expect("name").to_string_lossy().to_string(), std::fs::read(&p).expect("file"))
            })
            .collect();
        files.sort();
        (text, files)
    };
    let (a, fa) = run("a");
    let (b, fb) = run("b");
    assert_eq!(a.len(), 6, "{a:?}");
    assert!(a.iter().all(|x| !x.contains("\"error\"")), "{a:?}");
    assert_eq!(a, b);
    let names: Vec<&str> = fa.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["0001-plan.csv", "0002-hold.csv", "0003-resume.csv", "0004-abort.csv"]);
    assert!(fa == fb, "the files differ");
}

#[test]
fn a_closed_stdout_is_an_io_failure_status_1() {
    let out = temp_dir("cli-serve-closed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_swabplan"))
        .args(["serve", SCENE, "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("serve starts");
    drop(child.stdout.take());
    let mut stdin = child.stdin.take().expect("stdin");
    // The pipe may already be gone when the service fails first: then the write fails too.
    let _ = stdin.write_all(b"{\"type\":\"confirm\"}\n");
    drop(stdin);
    let status = child.wait().expect("exit");
    assert_eq!(status.code(), Some(1));
}

#[test]
fn with_a_measured_head_it_plans_what_run_plans_and_a_bad_head_file_is_status_2() {
    let out = temp_dir("cli-serve-head");
    let head = out.join("head.json");
    // The measured head of tests/cli_head.rs, which plans without moving the platform.
    std::fs::write(
        &head,
        r#"{"pose": {"position": [700, 0, 1200], "rpy_deg": [0, 0, 180]}, "pitch_deg": 10, "mouth": {"height": 45}}"#,
    )
    .expect("write");
    let head = head.to_str().expect("path");
    let mut s = Serve::start_with(&out, &["--head", head, "--seed", "3"]);
    s.send(r#"{"type":"plan"}"#);
    let plan = s.next();
    assert_eq!(plan["type"], json!("plan"), "{plan}");
    assert_eq!(plan["service"]["seed"], json!(3));
    let (status, answers) = s.finish();
    assert_eq!(status.code(), Some(0));
    check_answers(&answers);
    let run_dir = temp_dir("cli-serve-head-run");
    let run = swabplan(&["run", SCENE, "--head", head, "--seed", "3", "--out", run_dir.to_str().expect("path")]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let served = std::fs::read(plan["out"].as_str().expect("out")).expect("served");
    assert!(served == std::fs::read(run_dir.join("schedule.csv")).expect("run's"), "the schedules differ");

    // A head the platform must be moved for (`run --place`): no plan, said so, still serving.
    let mut s = Serve::start_with(&out, &["--head", "scenes/heads/wide_patient_63.yaml"]);
    s.send(r#"{"type":"plan","id":"w"}"#);
    let v = s.error("no_solution");
    assert!(v["error"]["message"].as_str().expect("m").starts_with("line 1: planning the task: "), "{v}");
    s.send(r#"{"type":"abort","t":0}"#);
    s.error("invalid_request");
    let (status, answers) = s.finish();
    assert_eq!(status.code(), Some(0));
    check_answers(&answers);

    let bad = out.join("bad.json");
    std::fs::write(&bad, r#"{"pose": {"position": [700, 0]}}"#).expect("write");
    let o = swabplan(&["serve", SCENE, "--head", bad.to_str().expect("path"), "--out", out.to_str().expect("path")]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.json:1:"), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The clinic scene's `world_from_head` (`head.pose`: at (700, 0, 1200), rpy (0, −10°, 180°)).
fn scene_head() -> nalgebra::Isometry3<f64> {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};
    Isometry3::from_parts(
        Translation3::new(700.0, 0.0, 1200.0),
        UnitQuaternion::from_euler_angles(0.0, -10f64.to_radians(), std::f64::consts::PI),
    )
}

/// A `head` request at `t` reporting `world_from_head`, with `extra` fields (`,"key":value`).
fn head_request(t: f64, world_from_head: &nalgebra::Isometry3<f64>, extra: &str) -> String {
    let (r, p, y) = world_from_head.rotation.euler_angles();
    let v = world_from_head.translation.vector;
    format!(
        r#"{{"type":"head","t":{t},"pose":[{},{},{},{},{},{}]{extra}}}"#,
        v.x,
        v.y,
        v.z,
        r.to_degrees(),
        p.to_degrees(),
        y.to_degrees()
    )
}

/// The answer to the update just sent is `continue`; then the session ends cleanly, every
/// answer fitting the schema, and `out` is removed.
fn continues_then_ends(mut s: Serve, out: &Path) {
    let again = s.next();
    assert_eq!(again["decision"], json!("continue"), "{again}");
    let (status, answers) = s.finish();
    assert_eq!(status.code(), Some(0));
    check_answers(&answers);
    let _ = std::fs::remove_dir_all(out);
}

/// A head come 60 mm nearer (along its own x, out of the mouth) while the swab speeds toward it
/// before the insertion: the service re-plans the remainder from a stop along the path, writes
/// the new schedule and runs it (an abort on it then works, from its own clock).
#[test]
fn a_head_come_nearer_is_replanned_and_the_new_plan_runs() {
    use nalgebra::Translation3;
    let out = temp_dir("cli-serve-replan");
    // 1.05 s into `insert` of the plan the service makes (`tasks/tests/replan_decide.rs`).
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/clinic.yaml");
    let planner = tasks::Planner::load(&path).expect("scene");
    let plan = planner.plan(&tasks::SequenceOptions::default()).expect("planned");
    let at = ((plan.step_interval(2).expect("insert").0 + 1.05) * 100.0).round() / 100.0;
    let mut s = Serve::running(&out, &[]);
    s.send(&head_request(at, &(scene_head() * Translation3::new(60.0, 0.0, 0.0)), ""));
    let h = s.next();
    assert_eq!(h["decision"], json!("replanned"), "{h}");
    assert!(h["certified_until"].as_f64().is_some_and(|c| c >= at + 0.5 - 1e-9), "{h}");
    let csv = h["out"].as_str().expect("out");
    assert!(csv.ends_with("0002-replan.csv") && std::path::Path::new(csv).exists(), "{csv}");
    s.send(r#"{"type":"abort","id":"a","t":1.0}"#);
    let a = s.next();
    assert_eq!((a["success"].clone(), a["at"].clone()), (json!(true), json!(1.0)), "{a}");
    let (status, _) = s.finish();
    assert_eq!(status.code(), Some(0));
    let _ = std::fs::remove_dir_all(&out);
}

/// The head turned 2° about its own vertical while the swab presses the posterior wall (16 s),
/// reported exactly and with no speed bound: the service moves the rest of the sampling with the
/// head (`reanchored`), writes and runs it; the same report again, on the new plan's clock, then
/// continues (the new plan is placed for that head).
#[test]
fn a_slightly_turned_head_in_the_mouth_is_reanchored_and_then_continues() {
    use nalgebra::UnitQuaternion;
    let out = temp_dir("cli-serve-reanchor");
    let mut s = Serve::running(&out, &["--head-speed-mm-s", "0"]);
    let head = scene_head() * UnitQuaternion::from_euler_angles(0.0, 0.0, 2f64.to_radians());
    let update = |t: f64| head_request(t, &head, r#","uncertainty":{"position_mm":0,"angle_deg":0}"#);
    s.send(&update(16.0));
    let h = s.next();
    assert_eq!(h["decision"], json!("reanchored"), "{h}");
    assert!(h["certified_until"].as_f64().is_some_and(|c| c >= 16.5 - 1e-9), "{h}");
    let csv = h["out"].as_str().expect("out");
    assert!(csv.ends_with("0002-replan.csv") && std::path::Path::new(csv).exists(), "{csv}");
    s.send(&update(0.5));
    continues_then_ends(s, &out);
}

/// The same 2° turn while sampling, with the mouth reported closed from 45 to 40 mm: the shape
/// changed, so the service does not move the strokes rigidly (`retreat_and_retry`, the refusal
/// says why); a later update without an opening keeps the 40 mm mouth (it does not re-anchor
/// either: the new plan was made for it and continues).
#[test]
fn a_closing_mouth_in_the_mouth_is_not_reanchored_and_is_kept() {
    use nalgebra::UnitQuaternion;
    let out = temp_dir("cli-serve-mouth");
    let mut s = Serve::running(&out, &["--head-speed-mm-s", "0"]);
    let head = scene_head() * UnitQuaternion::from_euler_angles(0.0, 0.0, 2f64.to_radians());
    let exact = r#","uncertainty":{"position_mm":0,"angle_deg":0}"#;
    s.send(&head_request(16.0, &head, &format!(r#"{exact},"mouth_opening_mm":40"#)));
    let h = s.next();
    assert_eq!(h["decision"], json!("retreat_and_retry"), "{h}");
    assert!(h["reason"].as_str().is_some_and(|r| r.contains("opening changed from 45.0 to 40.0 mm")), "{h}");
    s.send(&head_request(0.5, &head, exact));
    continues_then_ends(s, &out);
}

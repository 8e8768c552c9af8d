//! Corrupted input from outside the lab: URL hashes (a link) and change texts
//! (the browser hook's `set`). Starting from real ones, each is truncated at
//! every position, has bytes flipped, values of the wrong type, huge numbers,
//! NaN and deep nesting put in. Every case must end in a clear error or a
//! valid state, never a panic, and an error must leave the lab's scenarios
//! as they were.
// The lab runs natively here; the wasm build calls the same methods.
#![cfg(not(target_arch = "wasm32"))]

use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use egui_kittest::Harness;
use serde_json::{Map, Value, json};
use sosmc::{Preset, Scenario};
use sosmc_app::model::hash;
use sosmc_app::{Lab, Side, SosmcApp};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

/// A small deterministic generator (xorshift64*), so a failure names a case
/// that the next run meets again.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// An experiment changed in many places: both sides' poles, gains, the shared
/// noise, wind, gust, saturation and reference. Short runs keep the test quick.
fn changed_lab() -> Lab {
    let mut lab = Lab::default();
    lab.set_preset(Side::A, Preset::Eq19Complex);
    let mut b = lab.scenario(Side::B).clone();
    b.duration = 3.0;
    b.controller.gains.boundary_layer = 0.12;
    b.controller.gains.eps[2] = 1.7;
    b.controller.placement.x_theta = sosmc::Design::RealPoles([-1.5, -2.0, -2.5]);
    b.controller.placement.y_phi = Some(sosmc::Design::RealAndPair {
        real: -1.0,
        re: -2.0,
        im: 0.75,
    });
    b.noise.sigma_angle = 0.002;
    b.noise.seed = 42;
    b.disturbance.wind_force = [0.3, -0.2, 0.0];
    b.disturbance.gust = Some(sosmc::disturbance::Gust {
        start: 1.0,
        duration: 0.5,
        force: [1.0, 0.5, 0.0],
        torque: [0.0; 3],
    });
    b.mixer.saturate = true;
    b.mixer.omega_sq_max = 6.0;
    b.reference.shape = sosmc::Shape::MinJerk;
    b.reference.transition = 1.5;
    lab.set(Side::B, b).expect("a valid experiment");
    lab
}

/// Values of the wrong type or out of any sensible range.
fn bad_values() -> Vec<Value> {
    let mut deep_array = json!(1.0);
    let mut deep_object = json!(1.0);
    for _ in 0..40 {
        deep_array = json!([deep_array]);
        deep_object = json!({ "x": deep_object });
    }
    vec![
        json!("text"),
        json!(""),
        json!("NaN"),
        json!("inf"),
        Value::Null,
        json!(true),
        json!([]),
        json!([1, 2, 3]),
        json!({}),
        json!({"unknown": 1}),
        json!(0),
        json!(-0.0),
        json!(-1),
        json!(1e-320),
        json!(1e300),
        json!(-1e300),
        json!(f64::MAX),
        json!(f64::MIN),
        json!(u64::MAX),
        json!(i64::MIN),
        json!(4_294_967_296_u64),
        json!("x".repeat(5000)),
        deep_array,
        deep_object,
    ]
}

/// Text that is not valid JSON number syntax but looks like a number to a person.
const BAD_NUMBER_TEXT: [&str; 7] = [
    "NaN",
    "Infinity",
    "-Infinity",
    "1e999",
    "-1e999",
    "0x10",
    "1.2.3",
];

/// Every path to a leaf or an object in `v` (arrays are leaves: merge patches replace them whole).
fn paths(v: &Value, here: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    if let Value::Object(m) = v {
        for (k, child) in m {
            here.push(k.clone());
            out.push(here.clone());
            paths(child, here, out);
            here.pop();
        }
    }
}

fn set_at(v: &mut Value, path: &[String], new: Value) {
    let mut cur = v;
    for k in &path[..path.len() - 1] {
        match cur.get_mut(k) {
            Some(c) => cur = c,
            None => return,
        }
    }
    if let Some(m) = cur.as_object_mut() {
        m.insert(path[path.len() - 1].clone(), new);
    }
}

/// Structured corruptions of a JSON document, as text: every path gets every
/// bad value, an unknown sibling key, and its number written as non-JSON
/// (NaN, 1e999 …); then the whole text is nested too deep to parse.
fn json_mutations(doc: &Value) -> Vec<String> {
    let mut ps = Vec::new();
    paths(doc, &mut Vec::new(), &mut ps);
    let mut out = Vec::new();
    for p in &ps {
        for bad in bad_values() {
            let mut d = doc.clone();
            set_at(&mut d, p, bad);
            out.push(d.to_string());
        }
        let mut d = doc.clone();
        let mut sib = p.clone();
        if let Some(last) = sib.last_mut() {
            *last = format!("{last}_typo");
        }
        set_at(&mut d, &sib, json!(1));
        out.push(d.to_string());
        for text in BAD_NUMBER_TEXT {
            // A marker value placed by serde, then swapped for raw text.
            let mut d = doc.clone();
            set_at(&mut d, p, json!("@@MARK@@"));
            out.push(d.to_string().replace("\"@@MARK@@\"", text));
        }
    }
    for depth in [100, 127, 128, 129, 200, 5000] {
        out.push(format!("{}{}{}", "[".repeat(depth), doc, "]".repeat(depth)));
        out.push(format!(
            "{}{}{}",
            "{\"a\":".repeat(depth),
            doc,
            "}".repeat(depth)
        ));
    }
    out.push(doc.to_string().replace(':', ""));
    out.push(doc.to_string().replace('"', "'"));
    out.push(format!("{doc}{doc}"));
    out.push(format!("{doc} trailing"));
    out
}

/// Character-level corruptions of `text`: cut at every position, each
/// position replaced by a few characters or removed, and `random` cases of
/// several random edits at once.
fn text_mutations(text: &str, alphabet: &[char], random: usize, rng: &mut Rng) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    for i in 0..=chars.len() {
        out.push(chars[..i].iter().collect());
    }
    for i in 0..chars.len() {
        for &c in alphabet {
            if c != chars[i] {
                let mut v = chars.clone();
                v[i] = c;
                out.push(v.into_iter().collect());
            }
        }
        let mut v = chars.clone();
        v.remove(i);
        out.push(v.into_iter().collect());
    }
    for _ in 0..random {
        let mut v = chars.clone();
        for _ in 0..1 + rng.below(4) {
            let i = rng.below(v.len());
            match rng.below(3) {
                0 if !v.is_empty() => {
                    v[i] = alphabet[rng.below(alphabet.len())];
                }
                1 if !v.is_empty() => {
                    v.remove(i);
                }
                _ => v.insert(i.min(v.len()), alphabet[rng.below(alphabet.len())]),
            }
        }
        out.push(v.into_iter().collect());
    }
    out
}

/// Bytes flipped in the decoded payload: invalid UTF-8 and control characters
/// that a character-level edit of base64 text seldom produces.
fn byte_mutations(bytes: &[u8], rng: &mut Rng, n: usize) -> Vec<Vec<u8>> {
    (0..n)
        .map(|_| {
            let mut b = bytes.to_vec();
            for _ in 0..1 + rng.below(3) {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
            b
        })
        .collect()
}

fn as_hash(payload: &[u8]) -> String {
    format!("s={}", URL_SAFE_NO_PAD.encode(payload))
}

fn harness() -> Harness<'static, SosmcApp> {
    crate::support::harness(800.0)
}

fn scenarios(app: &SosmcApp) -> [Scenario; 2] {
    [
        app.lab.scenario(Side::A).clone(),
        app.lab.scenario(Side::B).clone(),
    ]
}

/// Both scenarios valid (a link's pair is made to share its experiment by the lab).
fn assert_valid(pair: &[Scenario; 2], case: &str) {
    for sc in pair {
        if let Err(e) = sc.validate() {
            panic!(
                "an invalid scenario was accepted ({e}) from {}",
                short(case)
            );
        }
    }
}

/// A valid state of the lab: both scenarios valid, sharing the experiment.
fn assert_valid_lab(pair: &[Scenario; 2], case: &str) {
    assert_valid(pair, case);
    assert_eq!(
        sosmc_app::model::lab::shared_part(&pair[0]),
        sosmc_app::model::lab::shared_part(&pair[1]),
        "A and B do not share the experiment after {}",
        short(case)
    );
}

fn short(case: &str) -> String {
    let c: String = case.chars().take(160).collect();
    if c.len() < case.len() {
        format!("{c}…")
    } else {
        c
    }
}

#[test]
fn corrupted_links_end_in_an_error_or_a_valid_state() {
    let t0 = Instant::now();
    let lab = changed_lab();
    let real = hash::encode(&lab);
    let decoded = hash::decode(&real).expect("the lab reads its own link");
    assert!(decoded.problems.is_empty(), "{:?}", decoded.problems);
    assert_eq!(decoded.scenarios[1], *lab.scenario(Side::B));

    let mut rng = Rng(0x5eed_1ab5);
    let b64: Vec<char> = ('A'..='Z')
        .chain('a'..='z')
        .chain('0'..='9')
        .chain(['-', '_'])
        .collect();
    // A valid base64 character, padding, URL and non-ASCII characters.
    let alphabet = ['A', '-', '=', '%', '#', 'é'];
    let mut cases = text_mutations(&real, &alphabet, 3000, &mut rng);
    // Random valid base64 characters: payloads that decode, to bytes that seldom are JSON.
    for _ in 0..1000 {
        let mut v: Vec<char> = real.chars().collect();
        let i = 2 + rng.below(v.len() - 2);
        v[i] = b64[rng.below(b64.len())];
        cases.push(v.into_iter().collect());
    }
    let payload = URL_SAFE_NO_PAD
        .decode(&real[2..])
        .expect("the lab writes base64");
    for b in byte_mutations(&payload, &mut rng, 1500) {
        cases.push(as_hash(&b));
    }
    let doc: Value = serde_json::from_slice(&payload).expect("the lab writes JSON");
    for text in json_mutations(&doc) {
        cases.push(as_hash(text.as_bytes()));
    }
    for extra in [
        "", "#", "s", "s=", "#s=", "s==", "s=e30", "s=W10", "s=bnVsbA", "s=IiI",
    ] {
        cases.push(extra.to_string());
    }
    cases.push(format!("s={}", "A".repeat(1 << 20)));
    cases.push(as_hash(&vec![b'['; 1 << 16]));
    let mut keys = Map::new();
    for i in 0..20_000 {
        keys.insert(format!("k{i}"), json!(i));
    }
    let wide = json!({"a": {"plant": keys.clone()}, "b": {"noise": keys}});
    cases.push(as_hash(wide.to_string().as_bytes()));

    let built = t0.elapsed();
    let (mut errors, mut partly, mut whole) = (0usize, 0usize, 0usize);
    let mut slowest = (std::time::Duration::ZERO, String::new());
    let mut outcomes = Vec::with_capacity(cases.len());
    for case in &cases {
        let t = Instant::now();
        let out = catch_unwind(AssertUnwindSafe(|| hash::decode(case)))
            .unwrap_or_else(|_| panic!("hash::decode panicked on {}", short(case)));
        let dt = t.elapsed();
        if dt > slowest.0 {
            slowest = (dt, short(case));
        }
        match &out {
            Ok(r) => {
                assert_valid(&r.scenarios, case);
                assert!(r.problems.iter().all(|p| !p.trim().is_empty()), "{case}");
                if r.problems.is_empty() {
                    whole += 1
                } else {
                    partly += 1
                }
            }
            Err(e) => {
                assert!(
                    e.starts_with("the link's state"),
                    "unclear error {e:?} for {case}"
                );
                errors += 1;
            }
        }
        outcomes.push(out);
    }
    let decode_time = t0.elapsed() - built;

    // Through the lab: an unreadable link changes nothing and says so; a
    // partly read one opens a valid lab and names what it left out.
    let mut h = harness();
    let defaults = scenarios(h.state());
    let mut opened = 0;
    for (i, (case, out)) in cases.iter().zip(outcomes).enumerate() {
        let Ok(r) = out else {
            let app = h.state_mut();
            app.unread_link = None;
            app.restore_from_hash(case);
            assert_eq!(
                scenarios(app),
                defaults,
                "an unreadable link changed the lab: {}",
                short(case)
            );
            if !case.trim_start_matches('#').is_empty() {
                assert!(
                    app.unread_link.as_ref().is_some_and(|u| !u.partly_read),
                    "{}",
                    short(case)
                );
            }
            continue;
        };
        // Opening runs both controllers: a sample of the readable links is enough.
        if i % 97 == 0 {
            let app = h.state_mut();
            app.restore_from_hash(case);
            // The lab flies B on A's experiment.
            let [a, b] = r.scenarios;
            let b = sosmc_app::model::lab::with_shared(&b, &a);
            assert_eq!(scenarios(app), [a, b], "{}", short(case));
            assert_eq!(app.unread_link.is_some(), !r.problems.is_empty());
            app.lab = Lab::new(defaults[0].clone(), defaults[1].clone());
            opened += 1;
        }
    }
    h.run();
    println!(
        "corrupted links: {} cases ({errors} errors, {partly} partly read, {whole} read whole; \
         {opened} opened in the lab) built in {built:.2?}, decoded in {decode_time:.2?}, \
         slowest {:.2?} ({}); total {:.2?}",
        cases.len(),
        slowest.0,
        slowest.1,
        t0.elapsed()
    );
    assert!(cases.len() >= 10_000, "{} cases", cases.len());
    assert!(errors > 0 && partly > 0 && whole > 0);
}

#[test]
fn corrupted_changes_end_in_an_error_or_a_valid_state() {
    let t0 = Instant::now();
    let mut h = harness();
    // Short runs: every accepted change re-runs a controller.
    let reply = h.state_mut().hook_set(r#"{"both": {"duration": 2}}"#);
    assert_eq!(reply["ok"], json!(true), "{reply}");
    let start = scenarios(h.state());

    let real = [
        json!({"b": {"controller": {"gains": {"boundary_layer": 0.1, "eps": [1, 1, 1.5, 1.5]}}}}),
        json!({"b": {"preset": "eq19"}}),
        json!({"a": {"controller": {"placement": {"x_theta": {"real_and_pair": {"real": -0.5, "re": -2.2, "im": 1.5}}}}}}),
        json!({"both": {"noise": {"sigma_angle": 0.002, "seed": 7},
            "disturbance": {"gust": {"start": 1, "duration": 0.5, "force": [1, 0, 0], "torque": [0, 0, 0]}}}}),
        json!({"b": {"dt": 0.002, "reference": {"shape": "min-jerk", "transition": 1.5}}}),
        json!({"a": {"mixer": {"saturate": true, "omega_sq_max": 5}},
            "b": {"plant": {"drag": [0.01, 0.01, 0.01, 0.02, 0.02, 0.02]}}}),
    ];
    let mut rng = Rng(0xc4a_6e5);
    let alphabet = [
        '{', '}', '"', ':', ',', '[', '9', '-', 'e', '.', 'n', ' ', '\\', '\u{0}', 'é',
    ];
    let mut cases = Vec::new();
    for r in &real {
        let text = r.to_string();
        cases.extend(text_mutations(&text, &alphabet, 300, &mut rng));
        cases.extend(json_mutations(r));
        for b in byte_mutations(text.as_bytes(), &mut rng, 100) {
            // A page's string is always valid Unicode: invalid bytes arrive replaced.
            cases.push(String::from_utf8_lossy(&b).into_owned());
        }
    }
    cases.extend(["", " ", "null", "[]", "{}", "{\"c\": {}}", "\"b\"", "1e999"].map(String::from));
    cases.push("[".repeat(1 << 16));
    let built = t0.elapsed();

    let (mut refused, mut accepted) = (0usize, 0usize);
    let mut slowest = (std::time::Duration::ZERO, String::new());
    for (i, case) in cases.iter().enumerate() {
        if i % 500 == 0 {
            // Back to the short experiment now and then, so accepted changes do not drift far.
            let app = h.state_mut();
            app.lab = Lab::new(start[0].clone(), start[1].clone());
        }
        let app = h.state_mut();
        let before = scenarios(app);
        let version = app.lab.version;
        let t = Instant::now();
        let reply = catch_unwind(AssertUnwindSafe(|| app.hook_set(case)))
            .unwrap_or_else(|_| panic!("set() panicked on {}", short(case)));
        let dt = t.elapsed();
        if dt > slowest.0 {
            slowest = (dt, short(case));
        }
        let after = scenarios(app);
        match reply["ok"].as_bool() {
            Some(true) => {
                assert_valid_lab(&after, case);
                for side in Side::BOTH {
                    let ran = app.lab.result(side).is_some() || app.lab.error(side).is_some();
                    assert!(ran, "no run for {} after {}", side.name(), short(case));
                }
                accepted += 1;
            }
            Some(false) => {
                let e = reply["error"].as_str().unwrap_or_default();
                assert!(
                    !e.trim().is_empty(),
                    "no reason for refusing {}",
                    short(case)
                );
                assert_eq!(
                    after,
                    before,
                    "a refused change changed the lab: {}",
                    short(case)
                );
                assert_eq!(
                    app.lab.version,
                    version,
                    "a refused change re-ran: {}",
                    short(case)
                );
                refused += 1;
            }
            None => panic!("set() replied {reply} to {}", short(case)),
        }
    }
    h.run();
    println!(
        "corrupted changes: {} cases ({refused} refused, {accepted} accepted) built in {built:.2?}, \
         slowest {:.2?} ({}); total {:.2?}",
        cases.len(),
        slowest.0,
        slowest.1,
        t0.elapsed()
    );
    assert!(cases.len() >= 10_000, "{} cases", cases.len());
    assert!(refused > 0 && accepted > 0);
}

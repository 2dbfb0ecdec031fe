//! The lateral guidance of seed 003 chapter 8 against the route-capture and
//! segment-transition cases of chapter 12.5-12.8, V&V-9 to V&V-17 (digest seed003-ch7-12
//! sections 6.5-6.8): the embedded `traffic/vv*` examples are run and their tracks and
//! guidance log checked in numbers, with Volant's laws and with the laws as the seed prints
//! them (`control_laws = "seed"`).
//!
//! Overshoot is measured in turn radii `r_t` (eq 8.19 at the nominal 30 deg bank) as the
//! largest excursion past the segment, on the side away from the one the aircraft came
//! from, while it follows that segment. The seed's "no overshoot" is read as below
//! [`Laws::none`]: 0.03 r_t with Volant's laws; 0.1 r_t with the seed's, whose route
//! following is underdamped (damping ratio 0.525, see `volant_traffic::corrections::
//! route_damping`) and overshoots every capture and transition by about 0.07 r_t.

mod common;

use common::{Row, assert_errors, guidance_log, run, tmp, with_seed_laws};
use volant_math::units::{M_PER_NMI, M_S_PER_KT, STANDARD_GRAVITY_M_S2, wrap_pi};
use volant_math::{Geodetic, WGS84};

/// Which laws fly a case, and what "no overshoot" means for them.
#[derive(Clone, Copy, Debug)]
enum Laws {
    Volant,
    Seed,
}

impl Laws {
    /// The largest overshoot, in turn radii, that counts as none.
    fn none(self) -> f64 {
        match self {
            Self::Volant => 0.03,
            Self::Seed => 0.1,
        }
    }
}

/// A case flown: its one aircraft's rows and its guidance log.
struct Case {
    name: &'static str,
    laws: Laws,
    rows: Vec<Row>,
    log: Vec<(f64, String)>,
}

fn fly(name: &'static str, laws: Laws) -> Case {
    let dir = tmp();
    let r = match laws {
        Laws::Volant => run(name, dir.path()),
        Laws::Seed => run(&with_seed_laws(name, dir.path()), &dir.path().join("out")),
    };
    assert_eq!(r.tracks.len(), 1, "{name}");
    let log = guidance_log(&r);
    let rows = r.tracks.into_values().next().unwrap();
    assert!(
        r.summary["stopped"].as_array().unwrap().is_empty(),
        "{name}"
    );
    Case {
        name,
        laws,
        rows,
        log,
    }
}

/// The turn radius at the row's true airspeed and the 30 deg nominal bank (eq 8.19), m.
fn r_t(row: &Row) -> f64 {
    let v = row["tas_kt"] * M_S_PER_KT;
    v * v / (STANDARD_GRAVITY_M_S2 * 30f64.to_radians().tan())
}

impl Case {
    /// The time of the first log line containing `text`.
    fn logged(&self, text: &str) -> Option<f64> {
        self.log
            .iter()
            .find(|(_, m)| m.contains(text))
            .map(|(t, _)| *t)
    }

    fn must_log(&self, text: &str) -> f64 {
        self.logged(text).unwrap_or_else(|| {
            panic!(
                "{} ({:?}): no {text:?} in {:?}",
                self.name, self.laws, self.log
            )
        })
    }

    /// Index of the first row following segment `k` (route mode).
    fn entry(&self, k: f64) -> usize {
        self.rows
            .iter()
            .position(|r| r.text("guidance") == "route" && r["segment"] == k)
            .unwrap_or_else(|| panic!("{}: segment {k} never followed", self.name))
    }

    /// The capture: the last row before route following starts (capture mode, its segment
    /// the capture segment) and the first row of route following.
    fn capture(&self) -> (&Row, &Row) {
        let i = self
            .rows
            .iter()
            .position(|r| r.text("guidance") == "route")
            .unwrap_or_else(|| panic!("{}: never captured", self.name));
        assert!(
            i > 0,
            "{}: following the route from the first row",
            self.name
        );
        (&self.rows[i - 1], &self.rows[i])
    }

    /// The overshoot past segment `k` while following it, in turn radii: the largest
    /// cross-track distance on the side opposite to the approach (the side of the last row
    /// before, when that row already measured from segment `k`, else of the first row on
    /// it).
    fn overshoot(&self, k: f64) -> f64 {
        let i = self.entry(k);
        let before = &self.rows[i.saturating_sub(1)];
        let side = if i > 0 && before["segment"] == k {
            before["cross_track_m"].signum()
        } else {
            self.rows[i]["cross_track_m"].signum()
        };
        self.rows[i..]
            .iter()
            .take_while(|r| r.text("guidance") == "route" && r["segment"] == k)
            .map(|r| -side * r["cross_track_m"] / r_t(r))
            .fold(0.0, f64::max)
    }

    /// The sign of the first bank beyond 1 deg: +1 right, -1 left.
    fn first_turn(&self) -> f64 {
        self.rows
            .iter()
            .find(|r| r["bank_deg"].abs() > 1.0)
            .map_or(0.0, |r| r["bank_deg"].signum())
    }

    /// The route was flown to its end: route following on every segment from `first` to
    /// `last`, the end logged, and the last segment's heading held after it.
    fn finished(&self, first: usize, last: usize) {
        for k in first..=last {
            self.entry(k as f64);
        }
        self.must_log("finished route R1");
        let end = self.rows.last().unwrap();
        assert_eq!(end.text("guidance"), "heading", "{}", self.name);
    }

    /// The dynamic fix logged for segment `k`: its distance before the leading fix, nm.
    fn dynamic_fix_nm(&self, k: usize) -> f64 {
        let key = format!("dynamic fix on segment {k} at");
        let (_, m) = self
            .log
            .iter()
            .find(|(_, m)| m.contains(&key))
            .unwrap_or_else(|| {
                panic!(
                    "{}: no dynamic fix on segment {k}: {:?}",
                    self.name, self.log
                )
            });
        let nm = m.rsplit("), ").next().unwrap();
        nm.split(' ').next().unwrap().parse().unwrap()
    }

    /// Every segment transition after the first followed segment is without overshoot,
    /// up to segment `last`.
    fn smooth_transitions(&self, from: usize, last: usize) {
        for k in from..=last {
            let o = self.overshoot(k as f64);
            eprintln!(
                "{} ({:?}): transition onto segment {k}: overshoot {o:.3} r_t",
                self.name, self.laws
            );
            assert!(o < self.laws.none(), "{}: segment {k}: {o}", self.name);
        }
    }
}

/// Both laws, each case.
fn both(name: &'static str, check: impl Fn(&Case)) {
    for laws in [Laws::Volant, Laws::Seed] {
        check(&fly(name, laws));
    }
}

/// V&V-9 (Figure 12.10): close to the route, headed the wrong way. The nearest segment is
/// chosen and a dynamic fix placed on it (3 r_t beyond the aircraft's along-track position:
/// 10.69 nm before F2 for an aircraft 17 nm before it); route following takes over at once
/// (the aircraft is 1.79 r_t off, inside the 2.58 r_t merge distance of a 170 deg heading
/// difference); the aircraft turns right, toward the segment, and slightly overshoots
/// (measured 0.19 r_t with either law: the geometry, not the law, sets it); then the 14 deg
/// transition at F2 is smooth.
#[test]
fn vv9_capture_close_and_headed_the_wrong_way() {
    both("traffic/vv9-capture-wrong-heading", |c| {
        assert_eq!(
            c.must_log("capturing route R1 (automatic) on segment 0"),
            0.0
        );
        let fix = c.dynamic_fix_nm(0);
        let first = &c.rows[0];
        let expected = (first["distance_to_go_m"] - 3.0 * r_t(first)) / M_PER_NMI;
        assert!((fix - expected).abs() < 0.01, "{fix} vs {expected}");
        let (before, _) = c.capture();
        assert!(before["time_s"] <= 1.0, "{}", before["time_s"]);
        let off = before["cross_track_m"] / r_t(before);
        assert!(off > 1.5 && off < 2.0, "{off}");
        assert_eq!(c.first_turn(), 1.0);
        let o = c.overshoot(0.0);
        eprintln!("V&V-9 ({:?}): overshoot {o:.3} r_t", c.laws);
        assert!(o > 0.05 && o < 0.3, "{o}");
        c.smooth_transitions(1, 1);
        c.finished(0, 1);
    });
}

/// V&V-10 (Figure 12.11): 25 nm from the capture segment. The aircraft turns left from 090
/// onto the bearing of the dynamic fix, a large intercept angle (measured 75 deg from the
/// segment), captures within one turn radius (0.94 r_t: the merge distance at 75 deg), with
/// no overshoot, and turns 120 deg onto the next segment, joined at an acute angle, with no
/// overshoot.
#[test]
fn vv10_capture_from_far_away() {
    both("traffic/vv10-capture-far", |c| {
        c.must_log("capturing route R1 (automatic) on segment 0");
        assert!(c.dynamic_fix_nm(0) > 20.0);
        assert_eq!(c.first_turn(), -1.0);
        let (before, _) = c.capture();
        let intercept = before["heading_deg"];
        assert!(intercept > 60.0 && intercept < 85.0, "{intercept}");
        let off = before["cross_track_m"].abs() / r_t(before);
        assert!(off <= 1.0, "{off}");
        let o = c.overshoot(0.0);
        assert!(o < c.laws.none(), "{o}");
        c.smooth_transitions(1, 1);
        c.finished(0, 1);
    });
}

/// V&V-11 (Figure 12.12): two turn radii off, heading straight at the segment. The dynamic
/// fix gives a smaller intercept angle than the original 90 deg (the heading turns down
/// through 045 toward the fix's bearing, 32 deg); well within one turn radius the aircraft
/// turns onto the segment with no overshoot.
#[test]
fn vv11_capture_headed_perpendicular() {
    both("traffic/vv11-capture-perpendicular", |c| {
        c.must_log("capturing route R1 (automatic) on segment 0");
        c.dynamic_fix_nm(0);
        assert_eq!(c.first_turn(), -1.0);
        let lowest = c
            .rows
            .iter()
            .filter(|r| r.text("guidance") == "capture-automatic")
            .map(|r| r["heading_deg"])
            .fold(f64::INFINITY, f64::min);
        assert!(lowest < 45.0 && lowest > 15.0, "{lowest}");
        let (before, _) = c.capture();
        assert!(before["cross_track_m"].abs() / r_t(before) < 0.5);
        assert!(c.overshoot(0.0) < c.laws.none());
        c.smooth_transitions(1, 1);
        c.finished(0, 1);
    });
}

/// V&V-12 (Figure 12.13): outside a corner, where criterion 1 finds no segment. Criterion 3
/// (the nearest trailing fix) picks the second segment; the dynamic fix is placed on it;
/// the capture is without overshoot.
#[test]
fn vv12_capture_from_between_segments() {
    both("traffic/vv12-capture-between-segments", |c| {
        c.must_log("capturing route R1 (automatic) on segment 1");
        c.dynamic_fix_nm(1);
        c.must_log("captured route R1 on segment 1");
        assert!(c.rows.iter().all(|r| r["segment"] != 0.0));
        assert!(c.overshoot(1.0) < c.laws.none());
        c.finished(1, 1);
    });
}

/// V&V-13 (Figure 12.14): vectored at the front end of the first segment. The capture
/// segment, found again every step, moves on to the second as the aircraft passes F2; the
/// vector (held at 045 until the merge) intercepts it and the aircraft turns onto it with
/// no overshoot; the 60 deg transition at F3 is without overshoot too.
#[test]
fn vv13_vectored_capture_moves_to_the_next_segment() {
    both("traffic/vv13-vectored-ambiguous", |c| {
        c.must_log("capturing route R1 (vectored) on segment 0");
        let capturing: Vec<&Row> = c
            .rows
            .iter()
            .filter(|r| r.text("guidance") == "capture-vectored")
            .collect();
        assert_eq!(capturing[0]["segment"], 0.0);
        assert_eq!(capturing.last().unwrap()["segment"], 1.0);
        assert!(
            capturing
                .iter()
                .all(|r| (r["heading_deg"] - 45.0).abs() < 0.01)
        );
        c.must_log("captured route R1 on segment 1");
        assert!(c.logged("will not intercept").is_none(), "{:?}", c.log);
        assert!(c.overshoot(1.0) < c.laws.none());
        c.smooth_transitions(2, 2);
        c.finished(1, 2);
    });
}

/// V&V-14 (Figure 12.15): vectored nearly against the route. The 190 deg vector is held
/// until the lateral distance is the merge distance `1.3 r_t (1 - cos a)`, 2.6 r_t for a
/// near 180 deg (measured 2.57 r_t at a = 170 deg); the aircraft then turns right, toward
/// the route, through 170 deg and merges with no overshoot.
#[test]
fn vv14_vectored_capture_against_the_route() {
    both("traffic/vv14-vectored-opposite", |c| {
        c.must_log("capturing route R1 (vectored) on segment 0");
        let (before, _) = c.capture();
        assert!(
            c.rows
                .iter()
                .filter(|r| r.text("guidance") == "capture-vectored")
                .all(|r| (r["heading_deg"] - 190.0).abs() < 0.01)
        );
        let merge = before["cross_track_m"] / r_t(before);
        eprintln!("V&V-14 ({:?}): merge at {merge:.3} r_t", c.laws);
        assert!((merge - 2.6).abs() < 0.26, "{merge}");
        assert_eq!(c.first_turn(), 1.0);
        assert!(c.overshoot(0.0) < c.laws.none());
        c.smooth_transitions(1, 1);
        c.finished(0, 1);
    });
}

/// V&V-15 (Figure 12.16): initial-fix capture from ahead of the route. The aircraft turns
/// back, passes through F1 (within the 0.1 nm capture radius) and only then follows the
/// route, turning round onto it: overshoot guaranteed (measured 1.6 r_t with Volant's laws,
/// 2.0 with the seed's).
#[test]
fn vv15_initial_fix_capture_from_ahead() {
    both("traffic/vv15-initial-fix-ahead", |c| {
        let (before, after) = c.capture();
        assert_eq!(before.text("guidance"), "capture-initial-fix");
        assert!(after["cross_track_m"].abs() < 0.1 * M_PER_NMI);
        assert!((after["distance_to_go_m"] / M_PER_NMI - 25.0).abs() < 0.5);
        let o = c.overshoot(0.0);
        eprintln!("V&V-15 ({:?}): overshoot {o:.3} r_t", c.laws);
        assert!(o > 1.0, "{o}");
        c.finished(0, 1);
    });
}

/// V&V-16 (Figure 12.17): initial-fix capture from behind the route. The aircraft flies
/// through F1 and onto the route with a small, nonzero overshoot (measured 0.09 r_t).
#[test]
fn vv16_initial_fix_capture_from_behind() {
    both("traffic/vv16-initial-fix-behind", |c| {
        let (before, after) = c.capture();
        assert_eq!(before.text("guidance"), "capture-initial-fix");
        assert!(after["cross_track_m"].abs() < 0.1 * M_PER_NMI);
        let o = c.overshoot(0.0);
        assert!(o > 0.01 && o < 0.3, "{o}");
        c.smooth_transitions(1, 1);
        c.finished(0, 1);
    });
}

/// V&V-17 (section 12.8): track changes of 15, 45, 90, 120 and 140 deg. Each turn starts
/// at the transition distance `1.3 r_t tan(a / 2)` before its fix (eq 8.9 with the 1.3
/// margin) and rolls out on the next segment without overshoot.
#[test]
fn vv17_segment_transitions() {
    let fixes = route_fixes("traffic/vv17-segment-transitions");
    both("traffic/vv17-segment-transitions", |c| {
        for (k, turn_deg) in [(1, 15.0), (2, 45.0), (3, 90.0), (4, 120.0), (5, 140.0)] {
            let (b0, _) = WGS84.rhumb_line(&fixes[k - 1], &fixes[k]);
            let (b1, _) = WGS84.rhumb_line(&fixes[k], &fixes[k + 1]);
            let a = wrap_pi(b1 - b0).abs();
            assert!(
                (a.to_degrees() - turn_deg).abs() < 1.0,
                "{k}: {}",
                a.to_degrees()
            );
            let i = c.entry(k as f64);
            let last = &c.rows[i - 1];
            assert_eq!(last["segment"], (k - 1) as f64);
            let l_offset = 1.3 * r_t(last) * (0.5 * a).tan();
            let step_m = last["ground_speed_kt"] * M_S_PER_KT;
            let to_go = last["distance_to_go_m"];
            // The last row before the turn is within one output interval (1 s) of its
            // start.
            assert!(
                (to_go - l_offset).abs() < step_m,
                "{k}: {to_go} vs {l_offset}"
            );
        }
        c.smooth_transitions(1, 5);
        c.finished(0, 5);
    });
}

/// The fixes of example `name`'s route `R1`, in order.
fn route_fixes(name: &str) -> Vec<Geodetic> {
    let e = volant_scenario::examples::find(name).unwrap();
    let t: toml::Table = toml::from_str(e.text).unwrap();
    let fixes = t["fix"].as_array().unwrap();
    let at = |id: &str| {
        let f = fixes.iter().find(|f| f["id"].as_str() == Some(id)).unwrap();
        Geodetic::from_degrees(
            f["lat_deg"].as_float().unwrap(),
            f["lon_deg"].as_float().unwrap(),
            0.0,
        )
    };
    t["route"].as_array().unwrap()[0]["fixes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|id| at(id.as_str().unwrap()))
        .collect()
}

/// A file with two fixes, a route and an aircraft starting on it.
const ROUTED: &str = r#"name = "routed"
[simulation]
duration_s = 60.0
[[fix]]
id = "A"
lat_deg = 40.0
lon_deg = -75.0
[[fix]]
id = "B"
lat_deg = 40.5
lon_deg = -75.0
[[route]]
id = "R1"
fixes = ["A", "B"]
[[aircraft]]
id = "N1"
type = "dc9"
lat_deg = 39.9
lon_deg = -75.1
altitude_ft = 15000.0
ias_kt = 280.0
heading_deg = 0.0
route = "R1"
[[command]]
at_s = 30.0
id = "N1"
direct_to = "B"
"#;

/// Bad fixes, routes and route commands: each a one-line error naming the file, the entry
/// and the value.
#[test]
fn bad_routes_name_file_entry_and_value() {
    volant_scenario::Scenario::from_toml(ROUTED, "r.toml").unwrap();
    let cases = [
        (
            ROUTED.replace("[\"A\", \"B\"]", "[\"A\", \"Q\"]"),
            "r.toml: route[0].fixes[1] = \"Q\": route \"R1\" names fix \"Q\", which is not defined",
        ),
        (
            ROUTED.replace("[\"A\", \"B\"]", "[\"A\"]"),
            "r.toml: route[0].fixes = [\"A\"]: route \"R1\" has fewer than two fixes",
        ),
        (
            ROUTED.replace("lat_deg = 40.5", "lat_deg = 40.0"),
            "r.toml: route[0].fixes[1] = \"B\": route \"R1\": fixes \"A\" and \"B\" are at the same place",
        ),
        (
            ROUTED.replace("direct_to = \"B\"", "direct_to = \"C\""),
            "r.toml: command[0].direct_to = \"C\": expected a [[fix]] id: A, B",
        ),
        (
            ROUTED.replace(
                "route = \"R1\"\n[[command]]",
                "route = \"R1\"\ncapture = \"magic\"\n[[command]]",
            ),
            "r.toml: aircraft[0].capture = \"magic\": expected \"automatic\", \"vectored\" or \"initial-fix\"",
        ),
        (
            ROUTED.replace("direct_to = \"B\"", "route = \"R1\"\ncapture = \"later\""),
            "r.toml: command[0].capture = \"later\": expected \"automatic\", \"vectored\" or \"initial-fix\"",
        ),
        (
            ROUTED.replace("route = \"R1\"\n[[command]]", "route = \"R2\"\n[[command]]"),
            "r.toml: aircraft[0].route = \"R2\": expected a [[route]] id: R1",
        ),
        (
            ROUTED.replace("id = \"B\"\nlat", "id = \"A\"\nlat"),
            "r.toml: fix[1].id = \"A\": fix \"A\" is already defined",
        ),
    ];
    assert_errors("r.toml", &cases);
}

//! Navigation errors and flight technical error (seed 003 chapters 9 and 11) against the
//! cases of sections 12.9-12.10, V&V-18 to V&V-24 (digest seed003-ch7-12 sections
//! 6.9-6.10): the embedded `traffic/vv18`..`vv24` examples are run and their tracks and
//! logs checked in numbers, and a run is checked to be the same at one and two threads
//! and to change, with the same statistics, with the seed.

mod common;

use common::{Row, Run, assert_errors, guidance_log, run, tmp};
use volant_math::units::M_PER_NMI;
use volant_math::{Geodetic, WGS84};

/// The lateral wander of a circuit case: the rms of the true cross track on the long
/// legs (segments 0, 2, 4 and 6, from 15 nm after the turn to 15 nm before the next, after
/// the first 10 minutes), nm, and the mean periods, min, of the FTE offset flown (`fte_m`)
/// and of the true cross track, from their zero crossings (Rice's formula: for a Gaussian
/// process it is `2 pi sigma_x / sigma_v`, the undamped period of eq 11.1).
fn wander(r: &Run) -> (f64, f64, f64, usize) {
    let (mut sum2, mut n, mut span) = (0.0, 0usize, 0.0);
    let (mut crossings, mut fte_crossings) = (0usize, 0usize);
    for rows in r.tracks.values() {
        let mut leg: Vec<(f64, f64, f64)> = Vec::new();
        let mut close = |leg: &mut Vec<(f64, f64, f64)>| {
            for w in leg.windows(2) {
                if w[0].1 * w[1].1 < 0.0 {
                    crossings += 1;
                }
                if w[0].2 * w[1].2 < 0.0 {
                    fte_crossings += 1;
                }
            }
            if let (Some(a), Some(b)) = (leg.first(), leg.last()) {
                span += b.0 - a.0;
            }
            leg.clear();
        };
        let mut last_segment = f64::NAN;
        for row in rows {
            let seg = row["segment"];
            let to_go = row["distance_to_go_m"] / M_PER_NMI;
            let on_leg = row.text("guidance") == "route"
                && seg % 2.0 == 0.0
                && (15.0..85.0).contains(&to_go)
                && row["time_s"] >= 600.0;
            if seg != last_segment || !on_leg {
                close(&mut leg);
            }
            last_segment = seg;
            if on_leg {
                let x = row["cross_track_m"] / M_PER_NMI;
                sum2 += x * x;
                n += 1;
                leg.push((row["time_s"], x, row["fte_m"]));
            }
        }
        close(&mut leg);
    }
    let period = |c: usize| 2.0 * span / c as f64 / 60.0;
    (
        (sum2 / n as f64).sqrt(),
        period(fte_crossings),
        period(crossings),
        n,
    )
}

/// V&V-18 to V&V-21 (section 12.9): the true track's lateral wander is the FTE's sigma
/// within 20 % (0.7 nm piloted, 0.13 nm FMS), FMS about 19 % of piloted, the wander's
/// period (the FTE offset's) in the 4-10 minute band, the same at both speeds within 20 %.
/// The track follows the offset through the guidance loop, which smooths it: its own
/// period is printed too.
#[test]
fn flight_technical_error_v_v_18_to_21() {
    let mut measured = Vec::new();
    for (name, sigma) in [
        ("traffic/vv18-piloted-fte-250kt", 0.7),
        ("traffic/vv19-piloted-fte-300kt", 0.7),
        ("traffic/vv20-fms-fte-250kt", 0.13),
        ("traffic/vv21-fms-fte-300kt", 0.13),
    ] {
        let dir = tmp();
        let r = run(name, dir.path());
        assert!(
            r.summary["stopped"].as_array().unwrap().is_empty(),
            "{name}"
        );
        let (rms, period, track_period, n) = wander(&r);
        eprintln!(
            "{name}: lateral rms {rms:.3} nm over {n} rows, period {period:.1} min (track {track_period:.1} min)"
        );
        assert!((rms / sigma - 1.0).abs() < 0.2, "{name}: {rms} nm");
        assert!((4.0..10.0).contains(&period), "{name}: {period} min");
        measured.push(rms);
    }
    let ratio = (measured[2] + measured[3]) / (measured[0] + measured[1]);
    eprintln!("FMS / piloted: {ratio:.3}");
    assert!((ratio / 0.186 - 1.0).abs() < 0.2, "{ratio}");
    for pair in measured.chunks(2) {
        assert!((pair[1] / pair[0] - 1.0).abs() < 0.2, "{pair:?}");
    }
}

/// V&V-22 (section 12.10.1): the GPS error's horizontal rms is the model's
/// sqrt(31^2 + 32^2) = 44.6 m within 10 % (the seed's 37.3 m is not a horizontal
/// distance: `volant_traffic::navigation::gps`), and invisible at route scale: the true
/// cross track below 0.05 nm rms.
#[test]
fn gps_v_v_22() {
    let dir = tmp();
    let r = run("traffic/vv22-gps", dir.path());
    let (mut e2, mut x2, mut n, mut nx) = (0.0, 0.0, 0usize, 0usize);
    for rows in r.tracks.values() {
        for row in rows {
            e2 += row["nav_error_m"].powi(2);
            n += 1;
            if row.text("guidance") == "route" && row["time_s"] > 120.0 {
                x2 += row["cross_track_m"].powi(2);
                nx += 1;
            }
        }
    }
    let (rms, xt) = ((e2 / n as f64).sqrt(), (x2 / nx as f64).sqrt() / M_PER_NMI);
    eprintln!("V&V-22: horizontal error rms {rms:.1} m, cross track rms {xt:.4} nm");
    let model = (31.0f64.powi(2) + 32.0f64.powi(2)).sqrt();
    assert!((rms / model - 1.0).abs() < 0.1, "{rms}");
    assert!(xt < 0.05, "{xt}");
}

fn one(r: &Run) -> &[Row] {
    assert_eq!(r.tracks.len(), 1);
    r.tracks.values().next().unwrap()
}

/// V&V-23 (section 12.10.2): on VN the track lies east of the route (left of the south-west
/// track: negative cross track), the switch to VS comes at the segment's midpoint within
/// 5 % of its length, the track then lies west, and the error shrinks toward VS.
#[test]
fn vor_dme_segment_v_v_23() {
    let dir = tmp();
    let r = run("traffic/vv23-vor-dme-segment", dir.path());
    let rows = one(&r);
    let log = guidance_log(&r);
    let switch = log
        .iter()
        .find(|(_, m)| m == "navigating on VOR/DME VS")
        .expect("a switch to VS")
        .0;
    let length = 63.246 * M_PER_NMI;
    let at = rows.iter().find(|row| row["time_s"] >= switch).unwrap();
    let fraction = at["distance_to_go_m"] / length;
    eprintln!("V&V-23: switch at {switch} s, {fraction:.3} of the segment to go");
    assert!((fraction - 0.5).abs() < 0.05, "{fraction}");
    let on = |station: &str, from: f64, to: f64| -> Vec<&Row> {
        rows.iter()
            .filter(|row| {
                row.text("navaid") == station
                    && row.text("guidance") == "route"
                    && (from..to).contains(&(row["distance_to_go_m"] / length))
            })
            .collect()
    };
    let north = on("VN", 0.55, 0.9);
    let south = on("VS", 0.1, 0.45);
    assert!(!north.is_empty() && !south.is_empty());
    assert!(north.iter().all(|row| row["cross_track_m"] < 0.0));
    assert!(south.iter().all(|row| row["cross_track_m"] > 0.0));
    let err: Vec<f64> = south.iter().map(|row| row["nav_error_m"]).collect();
    assert!(
        err.windows(2).all(|w| w[1] <= w[0] + 1.0),
        "shrinks toward VS"
    );
}

/// V&V-24 (section 12.10.2): segment 0 on S alone; the middle segment on N (the
/// dot-product rule, eqs 9.22-9.23); the true cross track on N's side (east: right of the
/// north-east track) after the switch; the error zero crossing N (below 0.05 nm, the
/// track within 0.1 nm of the route); and segment 0's
/// end found by DME: the believed position's distance to go to I1, at the last row on
/// segment 0, within 0.1 nm of the true one (the lateral error there is about 0.9 nm, what
/// a radial/radial fix would be off).
#[test]
fn vor_dme_route_v_v_24() {
    let dir = tmp();
    let r = run("traffic/vv24-vor-dme-route", dir.path());
    let rows = one(&r);
    // The station is chosen at the step after the segment changes (it reads the segment
    // the guidance flew): rows at a change are skipped.
    for w in rows.windows(2) {
        let row = &w[1];
        if row.text("guidance") == "route" && row["segment"] == w[0]["segment"] {
            let want = if row["segment"] == 0.0 { "S" } else { "N" };
            assert_eq!(row.text("navaid"), want, "at {} s", row["time_s"]);
        }
    }
    let first = rows.iter().find(|row| row["segment"] == 1.0).unwrap();
    let settled: Vec<&Row> = rows
        .iter()
        .filter(|row| row["segment"] >= 1.0 && row["time_s"] > first["time_s"] + 120.0)
        .collect();
    assert!(settled.iter().all(|row| row["cross_track_m"] > 0.0));
    let last = rows.iter().rfind(|row| row["segment"] == 2.0).unwrap();
    assert!(
        last["nav_error_m"] < 0.05 * M_PER_NMI,
        "{}",
        last["nav_error_m"]
    );
    assert!(
        last["cross_track_m"].abs() < 0.1 * M_PER_NMI,
        "{}",
        last["cross_track_m"]
    );

    let point = |lat: f64, lon: f64| WGS84.rhumb_point(&Geodetic::from_degrees(lat, lon, 0.0));
    let (s, i1) = (point(40.0, -75.0), point(40.416987, -74.891561));
    let v = s.vector_to(&i1, &WGS84);
    let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
    let along = |p: &volant_math::RhumbPoint| {
        let w = p.vector_to(&i1, &WGS84);
        (w[0] * v[0] + w[1] * v[1]) / l
    };
    let end = rows.iter().rfind(|row| row["segment"] == 0.0).unwrap();
    let believed = along(&point(end["nav_lat_deg"], end["nav_lon_deg"]));
    let truth = along(&point(end["lat_deg"], end["lon_deg"]));
    let lateral = end["nav_error_m"];
    eprintln!(
        "V&V-24: along-track error at the end of segment 0 {:.4} nm, total error {:.3} nm",
        (believed - truth) / M_PER_NMI,
        lateral / M_PER_NMI
    );
    assert!((believed - truth).abs() < 0.1 * M_PER_NMI);
    assert!(lateral > 0.5 * M_PER_NMI);
}

/// The same file and seed give identical tracks at one and two threads; another seed gives
/// other tracks with the same statistics.
#[test]
fn seeded_runs_are_reproducible() {
    let name = "traffic/vv18-piloted-fte-250kt";
    let tracks = |threads: usize, dir: &std::path::Path, file: &str| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| run(file, dir));
        std::fs::read_to_string(dir.join("tracks.csv")).unwrap()
    };
    let (a, b) = (tmp(), tmp());
    assert_eq!(tracks(1, a.path(), name), tracks(2, b.path(), name));

    let text = volant_scenario::examples::find(name)
        .unwrap()
        .text
        .replace("seed = 18", "seed = 1818");
    let c = tmp();
    let path = c.path().join("other-seed.toml");
    std::fs::write(&path, text).unwrap();
    let out = c.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let other = tracks(2, &out, path.to_str().unwrap());
    assert_ne!(
        other,
        std::fs::read_to_string(a.path().join("tracks.csv")).unwrap()
    );
    let (rms, _, _, _) = wander(&run(path.to_str().unwrap(), &out));
    assert!((rms / 0.7 - 1.0).abs() < 0.2, "{rms}");
}

/// Bad navigation input: each a one-line error naming the file, the entry and the value.
#[test]
fn bad_navigation_names_file_entry_and_value() {
    let base = r#"name = "n"
[simulation]
duration_s = 10.0
[[navaid]]
id = "VN"
kind = "vor-dme"
lat_deg = 40.0
lon_deg = -75.0
[[fix]]
id = "A"
navaid = "VN"
[[fix]]
id = "B"
lat_deg = 40.5
lon_deg = -75.0
[[aircraft]]
id = "X1"
type = "dc9"
lat_deg = 39.9
lon_deg = -75.0
altitude_ft = 10000.0
ias_kt = 250.0
heading_deg = 0.0
"#;
    let with = |s: &str| format!("{base}{s}\n");
    let navaid_kind = base.replace("kind = \"vor-dme\"", "kind = \"ndb\"");
    let unknown_navaid = base.replace("navaid = \"VN\"", "navaid = \"VX\"");
    let far_fix = base.replace(
        "id = \"A\"\nnavaid = \"VN\"",
        "id = \"A\"\nnavaid = \"VN\"\nlat_deg = 40.1\nlon_deg = -75.0",
    );
    assert_errors(
        "n.toml",
        &[
            (
                with("navigation = \"loran\""),
                "n.toml: aircraft[0].navigation = \"loran\": expected \"perfect\", \"gps\" or \"vor-dme\"",
            ),
            (
                with("fte = \"sloppy\""),
                "n.toml: aircraft[0].fte = \"sloppy\": expected \"none\", \"fms\" or \"piloted\"",
            ),
            (
                with("navigation = \"gps\"\nvor_bias_deg = 1.0"),
                "n.toml: aircraft[0].vor_bias_deg = 1: a receiver bias needs navigation = \"vor-dme\"",
            ),
            (
                navaid_kind,
                "n.toml: navaid[0].kind = \"ndb\": expected \"vor-dme\"",
            ),
            (
                unknown_navaid,
                "n.toml: fix[0].navaid = \"VX\": expected a [[navaid]] id: VN",
            ),
            (
                far_fix,
                "n.toml: fix[0].navaid = \"VN\": fix \"A\" is 11104 m from VOR/DME \"VN\": expected it at the station",
            ),
        ],
    );
}

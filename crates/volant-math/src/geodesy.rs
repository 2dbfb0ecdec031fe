//! WGS-84 geodesy: geodetic, geocentric and Earth-centred Earth-fixed (ECEF) coordinates,
//! local NED frames, the DIS frame, rhumb lines and great circles.
//!
//! Latitude is positive north and longitude positive east, in radians. Seed 003 counts
//! latitude positive *south* in its rate equations (Table 2.5); Volant does not, and the
//! traffic model converts at its edge.
//!
//! The DIS (Distributed Interactive Simulation, IEEE 1278) world frame of seed 003
//! section 2.8.6 is the conventional ECEF frame: origin at the Earth's centre, x through
//! the equator at the prime meridian, z through the north pole. [`dis_from_geodetic`] and
//! [`dis_velocity_from_ned`] name that use.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// An oblate ellipsoid of revolution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ellipsoid {
    /// Semi-major (equatorial) axis, m.
    pub a: f64,
    /// Flattening f = (a - b) / a.
    pub f: f64,
}

/// The WGS-84 ellipsoid (NIMA TR8350.2): a = 6378137 m, 1/f = 298.257223563.
pub const WGS84: Ellipsoid = Ellipsoid {
    a: 6_378_137.0,
    f: 1.0 / 298.257_223_563,
};

/// A geodetic position: latitude and longitude in radians, height above the ellipsoid in m.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Geodetic {
    /// Geodetic latitude, rad, positive north.
    pub lat: f64,
    /// Longitude, rad, positive east.
    pub lon: f64,
    /// Height above the ellipsoid, m.
    pub alt: f64,
}

impl Geodetic {
    /// A position from latitude and longitude in radians and height in metres.
    pub const fn new(lat: f64, lon: f64, alt: f64) -> Self {
        Self { lat, lon, alt }
    }

    /// A position from latitude and longitude in degrees and height in metres.
    pub fn from_degrees(lat_deg: f64, lon_deg: f64, alt_m: f64) -> Self {
        Self::new(lat_deg.to_radians(), lon_deg.to_radians(), alt_m)
    }
}

/// A position prepared for rhumb lines ([`Ellipsoid::rhumb_point`]): what every rhumb line
/// from or to it needs, so that a guidance law can take vectors to many fixes per step
/// for a few subtractions each.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RhumbPoint {
    /// Geodetic latitude, rad.
    pub lat: f64,
    /// Longitude, rad.
    pub lon: f64,
    /// Isometric latitude, rad.
    pub isometric: f64,
    /// Meridian arc from the equator, m.
    pub arc: f64,
}

impl RhumbPoint {
    /// The rhumb line to `to` as a north-east vector, m: its length is the rhumb distance
    /// and its direction the rhumb bearing (the vector of seed 003 eq 8.33). North is the
    /// meridian arc between the latitudes; east is `k dlon` with `k = dm / dpsi` (the mean
    /// parallel radius along the line, `N cos(lat)` for an east-west line). The longitude
    /// difference takes the short way round.
    #[inline]
    pub fn vector_to(&self, to: &RhumbPoint, ellipsoid: &Ellipsoid) -> [f64; 2] {
        let dlon = crate::units::wrap_pi(to.lon - self.lon);
        let dpsi = to.isometric - self.isometric;
        let dm = to.arc - self.arc;
        let k = if dpsi.abs() > 1e-12 {
            dm / dpsi
        } else {
            let mid = 0.5 * (self.lat + to.lat);
            ellipsoid.prime_vertical_radius(mid) * mid.cos()
        };
        [dm, k * dlon]
    }
}

impl Ellipsoid {
    /// Semi-minor (polar) axis b = a (1 - f), m.
    pub fn b(&self) -> f64 {
        self.a * (1.0 - self.f)
    }

    /// First eccentricity squared, e^2 = f (2 - f).
    pub fn e2(&self) -> f64 {
        self.f * (2.0 - self.f)
    }

    /// Second eccentricity squared, e'^2 = e^2 / (1 - e^2).
    pub fn ep2(&self) -> f64 {
        let e2 = self.e2();
        e2 / (1.0 - e2)
    }

    /// Radius of curvature in the prime vertical, N = a / sqrt(1 - e^2 sin^2 lat)
    /// (seed 003 eq 2.108, the east-west radius of the latitude/longitude rates).
    pub fn prime_vertical_radius(&self, lat: f64) -> f64 {
        self.a / (1.0 - self.e2() * lat.sin().powi(2)).sqrt()
    }

    /// Radius of curvature in the meridian, M = a (1 - e^2) / (1 - e^2 sin^2 lat)^(3/2)
    /// (seed 003 eq 2.107, the north-south radius of the latitude rate).
    pub fn meridian_radius(&self, lat: f64) -> f64 {
        let e2 = self.e2();
        self.a * (1.0 - e2) / (1.0 - e2 * lat.sin().powi(2)).powf(1.5)
    }

    /// Geodetic position to ECEF, m.
    pub fn ecef_from_geodetic(&self, g: &Geodetic) -> Vector3<f64> {
        let n = self.prime_vertical_radius(g.lat);
        let (slat, clat) = g.lat.sin_cos();
        let (slon, clon) = g.lon.sin_cos();
        Vector3::new(
            (n + g.alt) * clat * clon,
            (n + g.alt) * clat * slon,
            (n * (1.0 - self.e2()) + g.alt) * slat,
        )
    }

    /// ECEF to geodetic position.
    ///
    /// Bowring's iteration on the parametric latitude, which converges to machine
    /// precision in two or three steps for any point outside a few kilometres of the
    /// Earth's centre; it is run to convergence (at most 10 steps). The height uses
    /// `h = p cos(lat) + z sin(lat) - a sqrt(1 - e^2 sin^2 lat)`, which has no division by
    /// cos(lat) and so stays exact at the poles. On the polar axis the longitude is 0.
    pub fn geodetic_from_ecef(&self, r: &Vector3<f64>) -> Geodetic {
        let (a, b, e2, ep2) = (self.a, self.b(), self.e2(), self.ep2());
        let p = r.x.hypot(r.y);
        if p < 1e-9 {
            // On the polar axis (within a nanometre): longitude is undefined, report 0.
            let lat = std::f64::consts::FRAC_PI_2.copysign(r.z);
            return Geodetic::new(lat, 0.0, r.z.abs() - b);
        }
        let lon = r.y.atan2(r.x);
        // Iterate on t = tan(beta), the tangent of the parametric latitude, with square
        // roots instead of trigonometric functions; beta stays in (-90, 90) deg, so
        // cos(beta) > 0.
        let mut t = (r.z * a) / (p * b);
        let (mut num, mut den) = (r.z, p);
        for _ in 0..10 {
            let c = 1.0 / (1.0 + t * t).sqrt();
            let s = t * c;
            num = r.z + ep2 * b * s * s * s;
            den = p - e2 * a * c * c * c;
            let next = (1.0 - self.f) * num / den;
            let done = (next - t).abs() <= 1e-15 * t.abs().max(1.0);
            t = next;
            if done {
                break;
            }
        }
        let h = num.hypot(den);
        let (sl, cl) = (num / h, den / h);
        let alt = p * cl + r.z * sl - a * (1.0 - e2 * sl * sl).sqrt();
        Geodetic::new(num.atan2(den), lon, alt)
    }

    /// Geocentric latitude of the ellipsoid surface point below `lat`,
    /// `atan((1 - e^2) tan(lat))` (seed 003 eq 2.92), defined at the poles too.
    pub fn geocentric_latitude_surface(&self, lat: f64) -> f64 {
        ((1.0 - self.e2()) * lat.sin()).atan2(lat.cos())
    }

    /// Distance from the Earth's centre to the ellipsoid surface at geodetic latitude `lat`.
    pub fn surface_radius(&self, lat: f64) -> f64 {
        let n = self.prime_vertical_radius(lat);
        let (s, c) = lat.sin_cos();
        n * (c * c + (1.0 - self.e2()).powi(2) * s * s).sqrt()
    }

    /// Length of the meridian arc from the equator to geodetic latitude `lat`, m.
    ///
    /// Helmert's series in the third flattening n = f / (2 - f), to n^4 (error below
    /// 0.1 mm for WGS-84).
    pub fn meridian_arc(&self, lat: f64) -> f64 {
        let sines = [2.0, 4.0, 6.0, 8.0].map(|k| (k * lat).sin());
        self.meridian_arc_series(lat, sines)
    }

    /// The series of [`Ellipsoid::meridian_arc`] given the sines of 2, 4, 6 and 8 times
    /// the latitude.
    #[inline]
    fn meridian_arc_series(&self, lat: f64, [s2, s4, s6, s8]: [f64; 4]) -> f64 {
        let n = self.f / (2.0 - self.f);
        let (n2, n3, n4) = (n * n, n * n * n, n * n * n * n);
        let scale = self.a / (1.0 + n) * (1.0 + n2 / 4.0 + n4 / 64.0);
        scale
            * (lat - (1.5 * n - 9.0 / 16.0 * n3) * s2 + (15.0 / 16.0 * n2 - 15.0 / 32.0 * n4) * s4
                - 35.0 / 48.0 * n3 * s6
                + 315.0 / 512.0 * n4 * s8)
    }

    /// Isometric latitude psi = atanh(sin lat) - e atanh(e sin lat), the Mercator ordinate
    /// along which rhumb lines are straight.
    ///
    /// `atanh(sin lat)` is taken as `ln((1 + |sin lat|) / cos lat)` with the sign of the
    /// latitude: near the poles `atanh` of a sine close to 1 loses digits that this form
    /// keeps (its error is a few units of the last place times sec(lat), the conditioning
    /// of the function itself).
    pub fn isometric_latitude(&self, lat: f64) -> f64 {
        let (s, c) = lat.sin_cos();
        Self::conformal_atanh(s, c) - self.eccentric_atanh(s)
    }

    /// `atanh(s)` for `s = sin(lat)`, `c = cos(lat)`: `ln((1 + |s|) / c)` with the sign of
    /// `s`.
    #[inline]
    fn conformal_atanh(s: f64, c: f64) -> f64 {
        ((1.0 + s.abs()) / c).ln().copysign(s)
    }

    /// `e atanh(e s)` for `s` = sin(lat), the ellipsoid's term of the isometric latitude.
    /// For the Earth (and any ellipsoid with `e^2 <= 0.01`) it is the series
    /// `e^2 s (1 + u/3 + u^2/5 + ... + u^6/13)` in `u = e^2 s^2`, whose next term is below
    /// 1e-17 absolute: seven multiply-adds instead of a logarithm.
    #[inline]
    fn eccentric_atanh(&self, s: f64) -> f64 {
        let e2 = self.e2();
        if e2 > 0.01 {
            let e = e2.sqrt();
            return e * (e * s).atanh();
        }
        // Estrin's scheme: pairs of terms in parallel, not one chain of seven.
        let u = e2 * s * s;
        let u2 = u * u;
        let low = (1.0 + u * (1.0 / 3.0)) + u2 * (1.0 / 5.0 + u * (1.0 / 7.0));
        let high = (1.0 / 9.0 + u * (1.0 / 11.0)) + u2 * (1.0 / 13.0);
        e2 * s * (low + u2 * u2 * high)
    }

    /// Rhumb line (loxodrome) from `from` to `to` on the ellipsoid: the constant true
    /// bearing in [0, 2 pi) and the distance along it, m. Heights are ignored.
    ///
    /// Seed 003 section 8.5.4 computes the bearing on a Mercator chart and section 8.5.5
    /// the distance; the digest (seed003-ch7-12.md, section 2.5.4-2.5.5) records that the
    /// printed forms are spherical and mis-signed in places. This is the ellipsoidal form:
    /// bearing = atan2(dlon, dpsi), distance = dm / |cos bearing|, written as
    /// sqrt(dm^2 + (k dlon)^2) with k = dm / dpsi so that it is continuous through an
    /// east-west line, where k becomes the parallel radius N cos(lat). The longitude
    /// difference takes the short way round (|dlon| <= pi).
    pub fn rhumb_line(&self, from: &Geodetic, to: &Geodetic) -> (f64, f64) {
        let [n, e] = self
            .rhumb_point(from)
            .vector_to(&self.rhumb_point(to), self);
        (crate::units::wrap_two_pi(e.atan2(n)), n.hypot(e))
    }

    /// A point prepared for many rhumb lines from or to it ([`RhumbPoint::vector_to`]):
    /// its isometric latitude and meridian arc, computed once.
    ///
    /// The guidance computes one per aircraft per step, so the trigonometry is shared: one
    /// `sin_cos` of the latitude gives the sines of 2, 4, 6 and 8 times it by the
    /// multiple-angle formulas (the same series as [`Ellipsoid::meridian_arc`] and the
    /// same function as [`Ellipsoid::isometric_latitude`], to rounding; a test holds them
    /// together).
    pub fn rhumb_point(&self, g: &Geodetic) -> RhumbPoint {
        let (s, c) = crate::trig::sin_cos_within_half_turn(g.lat);
        let (s2, c2) = (2.0 * s * c, (c - s) * (c + s));
        let (s4, c4) = (2.0 * s2 * c2, (c2 - s2) * (c2 + s2));
        let s6 = s4 * c2 + c4 * s2;
        let s8 = 2.0 * s4 * c4;
        RhumbPoint {
            lat: g.lat,
            lon: g.lon,
            isometric: Self::conformal_atanh(s, c) - self.eccentric_atanh(s),
            arc: self.meridian_arc_series(g.lat, [s2, s4, s6, s8]),
        }
    }

    /// The point `distance_m` from `from` along the rhumb line of true bearing
    /// `bearing_rad`: the inverse of [`Ellipsoid::rhumb_line`] (the meridian arc inverted
    /// by Newton's method; height kept).
    pub fn rhumb_destination(
        &self,
        from: &Geodetic,
        bearing_rad: f64,
        distance_m: f64,
    ) -> Geodetic {
        let (s, c) = bearing_rad.sin_cos();
        let target = self.meridian_arc(from.lat) + distance_m * c;
        let mut lat = from.lat + distance_m * c / self.meridian_radius(from.lat);
        for _ in 0..8 {
            let step = (target - self.meridian_arc(lat)) / self.meridian_radius(lat);
            lat += step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        let dpsi = self.isometric_latitude(lat) - self.isometric_latitude(from.lat);
        let dlon = if (distance_m * c).abs() > 1e-9 * distance_m.max(1.0) {
            s / c * dpsi
        } else {
            distance_m * s / (self.prime_vertical_radius(from.lat) * from.lat.cos())
        };
        Geodetic::new(lat, crate::units::wrap_pi(from.lon + dlon), from.alt)
    }

    /// Rhumb line as the TGF computes it (seed 003 sections 8.5.4-8.5.5): spherical
    /// Mercator bearing with geodetic latitude, and distance on a sphere whose radius is the
    /// geocentric radius of the ellipsoid at the first point (eqs 2.107-2.108). Returns the
    /// bearing in [0, 2 pi) and the distance, m.
    ///
    /// Follows the digest's corrections: eq 8.27's wrap is `dl - sign(dl) 360 deg` (as
    /// printed it never ends), dl is in radians in eq 8.28, and `arctan_360` is atan2.
    /// Instead of switching to eq 8.32 for east-west lines, the distance is written
    /// `r sqrt(dlat^2 + (q dl)^2)` with `q = dlat / dpsi`, which equals eq 8.30 wherever
    /// that is defined and tends to eq 8.32 as dlat -> 0. North-south distances are up to
    /// 0.67 % off the ellipsoid's (the radius is not the meridian radius); use
    /// [`Ellipsoid::rhumb_line`] where accuracy matters more than matching the TGF.
    pub fn rhumb_line_tgf(&self, from: &Geodetic, to: &Geodetic) -> (f64, f64) {
        use std::f64::consts::FRAC_PI_4;
        let dlon = crate::units::wrap_pi(to.lon - from.lon);
        let merc = |lat: f64| (FRAC_PI_4 + 0.5 * lat).tan().ln();
        let dpsi = merc(to.lat) - merc(from.lat);
        let dlat = to.lat - from.lat;
        let q = if dpsi.abs() > 1e-12 {
            dlat / dpsi
        } else {
            from.lat.cos()
        };
        let radius = self.surface_radius(from.lat);
        let bearing = crate::units::wrap_two_pi(dlon.atan2(dpsi));
        (bearing, radius * dlat.hypot(q * dlon))
    }

    /// Rotation from ECEF to the local NED frame at geodetic `lat`, `lon`.
    pub fn dcm_ned_from_ecef(lat: f64, lon: f64) -> Matrix3<f64> {
        let (sl, cl) = lat.sin_cos();
        let (so, co) = lon.sin_cos();
        Matrix3::new(
            -sl * co,
            -sl * so,
            cl,
            -so,
            co,
            0.0,
            -cl * co,
            -cl * so,
            -sl,
        )
    }

    /// NED components of the ECEF point `r` relative to the reference position `origin`.
    pub fn ned_from_ecef(&self, origin: &Geodetic, r: &Vector3<f64>) -> Vector3<f64> {
        let r0 = self.ecef_from_geodetic(origin);
        Self::dcm_ned_from_ecef(origin.lat, origin.lon) * (r - r0)
    }

    /// The ECEF point at NED offset `ned` from the reference position `origin`.
    pub fn ecef_from_ned(&self, origin: &Geodetic, ned: &Vector3<f64>) -> Vector3<f64> {
        self.ecef_from_geodetic(origin)
            + Self::dcm_ned_from_ecef(origin.lat, origin.lon).transpose() * ned
    }
}

/// DIS world coordinates (seed 003 section 2.8.6, eqs 2.128-2.130) of a WGS-84 position;
/// identical to ECEF.
pub fn dis_from_geodetic(g: &Geodetic) -> Vector3<f64> {
    WGS84.ecef_from_geodetic(g)
}

/// DIS world-frame velocity (seed 003 eqs 2.131-2.133) from the NED velocity at `g`:
/// the NED-to-ECEF rotation applied to the velocity.
pub fn dis_velocity_from_ned(g: &Geodetic, v_ned: &Vector3<f64>) -> Vector3<f64> {
    Ellipsoid::dcm_ned_from_ecef(g.lat, g.lon).transpose() * v_ned
}

/// Great-circle distance between two points on a sphere of radius `radius_m` (haversine,
/// well conditioned for short and long arcs), m.
pub fn great_circle_distance(from: &Geodetic, to: &Geodetic, radius_m: f64) -> f64 {
    let dlat = to.lat - from.lat;
    let dlon = to.lon - from.lon;
    let h = (0.5 * dlat).sin().powi(2) + from.lat.cos() * to.lat.cos() * (0.5 * dlon).sin().powi(2);
    2.0 * radius_m * h.sqrt().min(1.0).asin()
}

/// Initial true bearing of the great circle from `from` to `to`, in [0, 2 pi).
pub fn great_circle_bearing(from: &Geodetic, to: &Geodetic) -> f64 {
    let dlon = to.lon - from.lon;
    let y = dlon.sin() * to.lat.cos();
    let x = from.lat.cos() * to.lat.sin() - from.lat.sin() * to.lat.cos() * dlon.cos();
    crate::units::wrap_two_pi(y.atan2(x))
}

/// Mean Earth radius R1 = (2a + b) / 3 of WGS-84 (IUGG), m: the default sphere for
/// great-circle distances.
pub const MEAN_EARTH_RADIUS_M: f64 = 6_371_008.771_415;

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: &Vector3<f64>, b: [f64; 3], tol: f64) {
        assert!((a - Vector3::from(b)).norm() < tol, "{a:?} vs {b:?}");
    }

    /// Reference ECEF coordinates from pymap3d 3.2.0 `geodetic2ecef` (and an independent
    /// closed-form evaluation, agreeing to 1e-9 m).
    #[test]
    fn ecef_matches_pymap3d() {
        let cases = [
            ((0.0, 0.0, 0.0), [6_378_137.0, 0.0, 0.0]),
            (
                (45.0, 45.0, 1000.0),
                [3_194_919.145, 3_194_919.145, 4_488_055.516],
            ),
            (
                (-33.9, 151.2, 50.0),
                [-4_643_982.395, 2_553_050.926, -3_537_273.235],
            ),
            (
                (89.9999, 10.0, 0.0),
                [10.999_709_7, 1.939_545_601, 6_356_752.314],
            ),
            ((-90.0, 0.0, 100.0), [0.0, 0.0, -6_356_852.314]),
            (
                (37.6, -122.4, 10_000.0),
                [-2_715_336.28, -4_278_685.332, 3_876_464.918],
            ),
            (
                (30.0, 60.0, 400_000.0),
                [2_937_333.4, 5_087_610.688, 3_370_373.735],
            ),
        ];
        for ((lat, lon, alt), want) in cases {
            let r = WGS84.ecef_from_geodetic(&Geodetic::from_degrees(lat, lon, alt));
            close(&r, want, 2e-3);
        }
    }

    /// Geocentric latitude and radius (pymap3d 3.2.0): 45 N 1000 m has point geocentric
    /// latitude 44.807607 deg and |r| = 6368489.538 m; the surface formula of seed 003
    /// eq 2.92 gives 44.80757678 deg at 45 N.
    #[test]
    fn geocentric_latitude_and_radius() {
        let g = Geodetic::from_degrees(45.0, 45.0, 1000.0);
        let r = WGS84.ecef_from_geodetic(&g);
        assert!((r.z.atan2(r.x.hypot(r.y)).to_degrees() - 44.807_607).abs() < 1e-6);
        assert!((r.norm() - 6_368_489.538).abs() < 1e-3);
        let psi = WGS84
            .geocentric_latitude_surface(45f64.to_radians())
            .to_degrees();
        assert!((psi - 44.807_576_78).abs() < 1e-8);
        let r0 = WGS84
            .ecef_from_geodetic(&Geodetic::from_degrees(45.0, 0.0, 0.0))
            .norm();
        assert!((WGS84.surface_radius(45f64.to_radians()) - r0).abs() < 1e-6);
    }

    #[test]
    fn poles_and_centre_axis() {
        for (lat, alt) in [(90.0, 0.0), (-90.0, 100.0), (90.0, 1.0e7), (-90.0, -5000.0)] {
            let g = Geodetic::from_degrees(lat, 0.0, alt);
            let back = WGS84.geodetic_from_ecef(&WGS84.ecef_from_geodetic(&g));
            assert!((back.lat - g.lat).abs() < 1e-11);
            assert!((back.alt - alt).abs() < 1e-6, "{alt} -> {}", back.alt);
        }
        // Exactly on the axis.
        let g = WGS84.geodetic_from_ecef(&Vector3::new(0.0, 0.0, 6_356_752.314_245_18));
        assert_eq!(g.lat, std::f64::consts::FRAC_PI_2);
        assert!(g.alt.abs() < 1e-6);
    }

    /// Meridian arc to the pole: the WGS-84 quarter meridian is 10001965.729 m.
    #[test]
    fn quarter_meridian() {
        let m = WGS84.meridian_arc(std::f64::consts::FRAC_PI_2);
        assert!((m - 10_001_965.729).abs() < 1e-3, "{m}");
    }

    /// Rhumb lines on WGS-84 checked with pymap3d 3.2.0 `loxodrome_inverse` and an
    /// independent quadrature of the meridian arc (agreeing to 1e-6 m).
    #[test]
    fn rhumb_lines_match_pymap3d() {
        let cases = [
            ((40.0, -74.0), (51.5, -0.12), 5_859_554.617, 77.400_390_92),
            ((0.0, 0.0), (0.0, 90.0), 10_018_754.17, 90.0),
            ((10.0, 10.0), (20.0, 30.0), 2_416_158.753, 62.744_255_53),
        ];
        for ((la1, lo1), (la2, lo2), dist, brg) in cases {
            let (b, d) = WGS84.rhumb_line(
                &Geodetic::from_degrees(la1, lo1, 0.0),
                &Geodetic::from_degrees(la2, lo2, 0.0),
            );
            assert!((d - dist).abs() < 0.01, "{d} vs {dist}");
            assert!(
                (b.to_degrees() - brg).abs() < 1e-7,
                "{} vs {brg}",
                b.to_degrees()
            );
        }
        // Reverse direction: bearing + 180 deg, same distance; westbound across the
        // antimeridian takes the short way.
        let (b, _) = WGS84.rhumb_line(
            &Geodetic::from_degrees(0.0, 90.0, 0.0),
            &Geodetic::from_degrees(0.0, 0.0, 0.0),
        );
        assert!((b.to_degrees() - 270.0).abs() < 1e-9);
        let (b, d) = WGS84.rhumb_line(
            &Geodetic::from_degrees(0.0, 179.0, 0.0),
            &Geodetic::from_degrees(0.0, -179.0, 0.0),
        );
        assert!((b.to_degrees() - 90.0).abs() < 1e-9);
        assert!((d - 2.0 * 10_018_754.17 / 90.0).abs() < 0.01);
    }

    /// The digest's rhumb test vectors for the TGF form (seed003-ch7-12.md section 2.5.5),
    /// nautical miles of 6076.11549 ft, and its local-radius table (eq 2.107: 3443.9191 nm
    /// at the equator, 3438.1699 nm at 45 deg, 3432.3723 nm at the pole).
    #[test]
    fn tgf_rhumb_matches_digest_vectors() {
        let nm = 6076.115_49 * crate::units::M_PER_FT;
        // The digest's radius uses the document's rounded b = 20925650 ft, f = 1/298.257.
        let tgf = Ellipsoid {
            a: 20_925_650.0 * crate::units::M_PER_FT,
            f: 1.0 / 298.257,
        };
        for (lat, r) in [(0.0, 3443.9191), (45.0, 3438.1699), (90.0, 3432.3723)] {
            assert!((tgf.surface_radius(f64::to_radians(lat)) / nm - r).abs() < 1e-4);
        }
        let cases = [
            ((0.0, 0.0), (1.0, 0.0), 0.0, 60.107_727),
            ((0.0, 0.0), (0.0, 1.0), 90.0, 60.107_727),
            ((0.0, 0.0), (1.0, 1.0), 44.998_545, 85.003_005),
            ((40.0, -75.0), (41.0, -74.0), 37.248_713, 75.406_650),
            ((40.0, -75.0), (39.0, -76.0), 217.653_831, 75.816_159),
            ((40.0, -75.0), (40.0, -70.0), 90.0, 229.908_589),
            ((10.0, 179.5), (10.5, -179.5), 63.064_385, 66.339_034),
            ((45.0, 0.0), (44.0, 1.0), 144.502_626, 73.706_276),
            ((30.0, -90.0), (31.0, -90.5), 336.693_365, 65.393_754),
        ];
        for ((la1, lo1), (la2, lo2), brg, dist) in cases {
            let (b, d) = tgf.rhumb_line_tgf(
                &Geodetic::from_degrees(la1, lo1, 0.0),
                &Geodetic::from_degrees(la2, lo2, 0.0),
            );
            assert!(
                (b.to_degrees() - brg).abs() < 2e-6,
                "{} vs {brg}",
                b.to_degrees()
            );
            assert!((d / nm - dist).abs() < 2e-6, "{} vs {dist}", d / nm);
        }
    }

    /// Great circle (haversine) from pymap3d-independent evaluation on R = 6371008.8 m:
    /// New York to London 5620496.652 m, initial bearing 50.76182219 deg.
    #[test]
    fn great_circle_new_york_london() {
        let a = Geodetic::from_degrees(40.0, -74.0, 0.0);
        let b = Geodetic::from_degrees(51.5, -0.12, 0.0);
        assert!((great_circle_distance(&a, &b, 6_371_008.8) - 5_620_496.652).abs() < 1e-2);
        assert!((great_circle_bearing(&a, &b).to_degrees() - 50.761_822_19).abs() < 1e-7);
        let r1 = (2.0 * WGS84.a + WGS84.b()) / 3.0;
        assert!((r1 - MEAN_EARTH_RADIUS_M).abs() < 1e-5);
    }

    #[test]
    fn ned_frame_axes() {
        // At 0 N 0 E, north is +z ECEF, east is +y, down is -x.
        let c = Ellipsoid::dcm_ned_from_ecef(0.0, 0.0);
        close(&(c * Vector3::new(0.0, 0.0, 1.0)), [1.0, 0.0, 0.0], 1e-15);
        close(&(c * Vector3::new(0.0, 1.0, 0.0)), [0.0, 1.0, 0.0], 1e-15);
        close(&(c * Vector3::new(-1.0, 0.0, 0.0)), [0.0, 0.0, 1.0], 1e-15);
        // A point 1000 m up is 1000 m "up" (negative down) in NED.
        let o = Geodetic::from_degrees(37.0, -122.0, 0.0);
        let up = WGS84.ecef_from_geodetic(&Geodetic { alt: 1000.0, ..o });
        close(&WGS84.ned_from_ecef(&o, &up), [0.0, 0.0, -1000.0], 1e-8);
        let v = dis_velocity_from_ned(&o, &Vector3::new(100.0, 0.0, 0.0));
        assert!((v.norm() - 100.0).abs() < 1e-12);
    }

    /// The isometric latitude against the closed form `atanh(sin lat) - e atanh(e sin lat)`
    /// evaluated in 40-digit arithmetic (mpmath), to a few units of the last place times
    /// sec(lat); the rhumb point's, from its own sine and cosine, alike.
    #[test]
    fn isometric_latitude_to_the_last_places() {
        for (deg, psi) in [
            (45.0, 0.876_634_653_434_598_9),
            (60.0, 1.311_150_661_784_271_7),
            (-89.9, -7.037_249_616_490_683_8),
            (89.99, 9.339_834_950_631_957),
        ] {
            let lat = f64::to_radians(deg);
            let tol = 8.0 * f64::EPSILON / lat.cos();
            let g = Geodetic::new(lat, 0.0, 0.0);
            assert!((WGS84.isometric_latitude(lat) - psi).abs() < tol, "{deg}");
            assert!((WGS84.rhumb_point(&g).isometric - psi).abs() < tol, "{deg}");
        }
    }

    proptest! {
        /// Round trip geodetic -> ECEF -> geodetic to 1e-9 deg and 1 mm from 10 km below
        /// the ellipsoid to 40000 km above, at every latitude including the poles.
        #[test]
        fn geodetic_round_trip(lat in -90.0f64..=90.0, lon in -180.0f64..180.0, alt in -1.0e4f64..4.0e7) {
            let g = Geodetic::from_degrees(lat, lon, alt);
            let back = WGS84.geodetic_from_ecef(&WGS84.ecef_from_geodetic(&g));
            prop_assert!((back.lat - g.lat).to_degrees().abs() < 1e-9);
            if lat.abs() < 89.999_999 {
                prop_assert!(crate::units::wrap_pi(back.lon - g.lon).to_degrees().abs() < 1e-9);
            }
            prop_assert!((back.alt - alt).abs() < 1e-3);
        }

        #[test]
        fn ned_ecef_round_trip(lat in -89.0f64..89.0, lon in -180.0f64..180.0, n in -1e5f64..1e5, e in -1e5f64..1e5, d in -1e4f64..1e3) {
            let o = Geodetic::from_degrees(lat, lon, 100.0);
            let ned = Vector3::new(n, e, d);
            let back = WGS84.ned_from_ecef(&o, &WGS84.ecef_from_ned(&o, &ned));
            prop_assert!((back - ned).norm() < 1e-6);
            prop_assert!(crate::rotation::is_rotation(&Ellipsoid::dcm_ned_from_ecef(o.lat, o.lon), 1e-14));
        }

        /// Going the rhumb line's distance along its bearing from its start reaches its end.
        #[test]
        fn rhumb_destination_inverts_the_rhumb_line(
            la1 in -70.0f64..70.0, lo1 in -180.0f64..180.0,
            dla in -3.0f64..3.0, dlo in -3.0f64..3.0,
        ) {
            let a = Geodetic::from_degrees(la1, lo1, 0.0);
            let b = Geodetic::from_degrees(la1 + dla, crate::units::wrap_pi((lo1 + dlo).to_radians()).to_degrees(), 0.0);
            let (bearing, d) = WGS84.rhumb_line(&a, &b);
            let c = WGS84.rhumb_destination(&a, bearing, d);
            prop_assert!((c.lat - b.lat).abs() < 1e-10, "{} vs {}", c.lat, b.lat);
            prop_assert!(crate::units::wrap_pi(c.lon - b.lon).abs() < 1e-9, "{} vs {}", c.lon, b.lon);
        }

        /// A rhumb line along a meridian is the meridian arc.
        #[test]
        fn rhumb_meridian_is_meridian_arc(la1 in -80.0f64..80.0, la2 in -80.0f64..80.0, lon in -180.0f64..180.0) {
            let a = Geodetic::from_degrees(la1, lon, 0.0);
            let b = Geodetic::from_degrees(la2, lon, 0.0);
            let (_, d) = WGS84.rhumb_line(&a, &b);
            let m = (WGS84.meridian_arc(b.lat) - WGS84.meridian_arc(a.lat)).abs();
            prop_assert!((d - m).abs() < 1e-6);
        }

        /// The series of the eccentric term of the isometric latitude is its logarithmic
        /// form to a few units of the last place, on the Earth and on an ellipsoid flat
        /// enough to take the logarithm instead (e^2 = 0.02).
        #[test]
        fn eccentric_term_series_is_its_logarithm(lat in -89.99f64..89.99) {
            let s = lat.to_radians().sin();
            let e = WGS84.e2().sqrt();
            let exact = e * (e * s).atanh();
            prop_assert!((WGS84.eccentric_atanh(s) - exact).abs() <= 4.0 * f64::EPSILON * exact.abs());
            let flat = Ellipsoid { a: 1.0, f: 0.01005 };
            let e = flat.e2().sqrt();
            prop_assert!(flat.e2() > 0.01);
            prop_assert_eq!(flat.eccentric_atanh(s), e * (e * s).atanh());
        }

        /// The rhumb point's shared trigonometry gives the meridian arc and the isometric
        /// latitude of their own functions, to rounding (1e-9 m of arc; units of the last
        /// place of the isometric latitude times sec(lat), its own conditioning).
        #[test]
        fn rhumb_point_is_its_parts(lat in -89.9f64..89.9) {
            let g = Geodetic::from_degrees(lat, 10.0, 0.0);
            let p = WGS84.rhumb_point(&g);
            prop_assert!((p.arc - WGS84.meridian_arc(g.lat)).abs() < 1e-8, "{}", p.arc - WGS84.meridian_arc(g.lat));
            let conditioning = 1.0 / g.lat.cos();
            prop_assert!((p.isometric - WGS84.isometric_latitude(g.lat)).abs() < 8.0 * f64::EPSILON * conditioning);
        }
    }
}

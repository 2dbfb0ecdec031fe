//! Volant mathematics: exact units, rotations and quaternions, WGS-84 geodesy and
//! N-dimensional gridded tables, and the file diagnostics every loader shares. Everything is
//! SI and radians unless a name says otherwise.
//!
//! ```
//! use volant_math::units::{M_PER_FT, M_S_PER_KT};
//! use volant_math::{Geodetic, WGS84};
//!
//! // The north pole on the WGS-84 ellipsoid lies on the z axis at the semi-minor axis
//! // b = 6,356,752.3142 m (NIMA TR8350.2, Table 3.3).
//! let pole = WGS84.ecef_from_geodetic(&Geodetic::from_degrees(90.0, 0.0, 0.0));
//! assert!(pole.x.abs() < 1e-6 && (pole.z - 6_356_752.3142).abs() < 1e-4);
//!
//! // Geodetic -> ECEF -> geodetic returns the position (San Francisco at 10,000 m).
//! let sfo = Geodetic::from_degrees(37.6, -122.4, 10_000.0);
//! let back = WGS84.geodetic_from_ecef(&WGS84.ecef_from_geodetic(&sfo));
//! assert!((back.lat - sfo.lat).abs() < 1e-12 && (back.alt - sfo.alt).abs() < 1e-6);
//!
//! // Units are exact by definition: 1 ft = 0.3048 m, 1 kt = 1852 m per hour.
//! assert!((35_000.0 * M_PER_FT - 10_668.0).abs() < 1e-9);
//! assert!((250.0 * M_S_PER_KT - 128.611_111).abs() < 1e-6);
//! ```

pub mod diagnostics;
pub mod geodesy;
pub mod rotation;
pub mod table;
pub mod trig;
pub mod units;

pub use geodesy::{Ellipsoid, Geodetic, RhumbPoint, WGS84};
pub use nalgebra::{Matrix3, Vector3};
pub use rotation::{EulerAngles, Quaternion};
pub use table::{Axis, Bracket, OutOfRange, Table, TableError, TableSet};

//! One rigid body on a line along gravity: the equation of motion that the drop test's sled and
//! the parachute's bodies share.
//!
//! It lives in its own module, not in `parachute.rs`, so that the drop test (the report's
//! MADLOT) and the parachute both import it and neither imports the other: the report's sled
//! does not come to depend on a newer model, and a change to the parachute cannot reach it.

/// Acceleration of a body of `mass` under gravity `g` (positive along the axis) and a retarding
/// `force` (positive against the axis): `g - force / mass`, MADLOT's `P(1) = 32.155 - FTR/M`.
/// One division and one subtraction, in that order: the drop test's outputs depend on the bits.
#[inline]
pub fn hanging_acceleration(g: f64, force: f64, mass: f64) -> f64 {
    g - force / mass
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_balances_a_force_equal_to_it() {
        assert_eq!(hanging_acceleration(9.80665, 9.80665 * 3.0, 3.0), 0.0);
        assert_eq!(hanging_acceleration(32.155, 0.0, 0.274), 32.155);
    }
}

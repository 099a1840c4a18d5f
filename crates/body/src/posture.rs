//! A still posture from joint angles: a reference gait (a human's hip, knee and ankle angles)
//! drawn on this body's segments, beside the model's own frames in Fig. 3a.

use crate::biped::Biped;
use crate::config::{BodyConfig, BodyError, LaunchConfig, LegAngles};
use crate::draw::Pose;
use crate::terrain::Terrain;

/// The body at rest with these joint angles (clinical convention, degrees), its pelvis
/// level and its lowest point on flat ground, built by the same forward kinematics as the
/// launch pose. Each angle is first clamped to the body's joint limits, so that any
/// reference can be drawn (a non-finite angle becomes the lower limit).
///
/// # Errors
/// The body description is invalid.
pub fn posture(cfg: &BodyConfig, left: LegAngles, right: LegAngles) -> Result<Pose, BodyError> {
    cfg.validate()?;
    let j = cfg.joints;
    // `max` then `min` rather than `clamp`: a NaN becomes the lower limit instead of staying NaN.
    let lim = |v: f64, r: [f64; 2]| v.max(r[0]).min(r[1]);
    let within = |a: LegAngles| LegAngles {
        hip_deg: lim(a.hip_deg, j.hip_deg),
        knee_deg: lim(a.knee_deg, j.knee_deg),
        ankle_deg: lim(a.ankle_deg, j.ankle_deg),
        toe_deg: lim(a.toe_deg, j.toe_deg),
    };
    let mut still = cfg.clone();
    still.launch = LaunchConfig {
        forward_velocity: 0.0,
        pelvis_pitch_deg: 0.0,
        clearance: 0.0,
        left: within(left),
        right: within(right),
    };
    Ok(Biped::new(&still, &Terrain::flat())?.pose())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angles(hip: f64, knee: f64, ankle: f64) -> LegAngles {
        LegAngles {
            hip_deg: hip,
            knee_deg: knee,
            ankle_deg: ankle,
            toe_deg: 0.0,
        }
    }

    fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    #[test]
    fn a_posture_has_the_angles_and_segments_it_was_given_and_stands_on_the_ground() {
        let cfg = BodyConfig::default();
        let p = posture(&cfg, angles(30.0, 60.0, 0.0), angles(-10.0, 0.0, 10.0)).expect("pose");
        let [l, r] = p.legs;
        // Thigh and shank keep their lengths.
        for leg in [l, r] {
            assert!((dist(leg.hip, leg.knee) - cfg.thigh.length).abs() < 1e-4);
            assert!((dist(leg.knee, leg.ankle) - cfg.shank.length).abs() < 1e-4);
        }
        // Hip flexion swings the thigh forward (+x) of the hip: 30 degrees from vertical.
        let thigh = (l.knee[0] - l.hip[0])
            .atan2(l.hip[1] - l.knee[1])
            .to_degrees();
        assert!((thigh - 30.0).abs() < 0.05, "left thigh at {thigh}");
        let thigh = (r.knee[0] - r.hip[0])
            .atan2(r.hip[1] - r.knee[1])
            .to_degrees();
        assert!((thigh + 10.0).abs() < 0.05, "right thigh at {thigh}");
        // The left knee flexes by 60 degrees: the shank turns back from the thigh.
        let shank = (l.ankle[0] - l.knee[0])
            .atan2(l.knee[1] - l.ankle[1])
            .to_degrees();
        assert!(
            (thigh_of(l) - shank - 60.0).abs() < 0.05,
            "left shank at {shank}"
        );
        // The lowest point is on the ground.
        let lowest = [l, r]
            .iter()
            .flat_map(|g| [g.heel[1], g.mtp[1], g.toe[1]])
            .fold(f64::INFINITY, f64::min);
        assert!(lowest.abs() < 2e-3, "lowest point at {lowest} m");
    }

    fn thigh_of(leg: crate::draw::LegPose) -> f64 {
        (leg.knee[0] - leg.hip[0])
            .atan2(leg.hip[1] - leg.knee[1])
            .to_degrees()
    }

    #[test]
    fn angles_past_the_limits_are_drawn_at_the_limits() {
        let cfg = BodyConfig::default();
        let [lo, hi] = cfg.joints.ankle_deg;
        let beyond = posture(
            &cfg,
            angles(20.0, -5.0, hi + 40.0),
            angles(0.0, 0.0, f64::NAN),
        );
        let at = posture(&cfg, angles(20.0, 0.0, hi), angles(0.0, 0.0, lo));
        assert_eq!(beyond.expect("pose"), at.expect("pose"));
    }
}

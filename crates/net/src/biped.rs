//! The biped body's interface: its sensor and muscle names and the kind of each sensor.
//!
//! This is a copy of the names `spinal_body::sensor_names()` and `muscle_names()` give,
//! kept here so that checking a network does not pull the physics engine into the build.
//! The two lists must agree; a test of the root crate compares them.

use crate::graph::SensorKind;

/// The sides of the biped, in the order the names are listed.
const SIDES: [&str; 2] = ["L", "R"];

/// The muscles of one leg (an antagonistic pair per joint).
const MUSCLES: [&str; 6] = [
    "hip_flexor",
    "hip_extensor",
    "knee_flexor",
    "knee_extensor",
    "ankle_dorsiflexor",
    "ankle_plantarflexor",
];

/// The sensors of one leg that are not per muscle.
const LEG_SENSORS: [(&str, SensorKind); 8] = [
    ("heel_contact", SensorKind::Force),
    ("toe_contact", SensorKind::Force),
    ("hip_angle", SensorKind::Angle),
    ("knee_angle", SensorKind::Angle),
    ("ankle_angle", SensorKind::Angle),
    ("hip_velocity", SensorKind::Velocity),
    ("knee_velocity", SensorKind::Velocity),
    ("ankle_velocity", SensorKind::Velocity),
];

/// Every biped sensor, flattened (`heel_contact[L]`, `hip_flexor_length[R]`, ...), with its kind.
pub(crate) fn sensors() -> Vec<(String, SensorKind)> {
    let mut out = Vec::new();
    for side in SIDES {
        for (name, kind) in LEG_SENSORS {
            out.push((format!("{name}[{side}]"), kind));
        }
        for m in MUSCLES {
            out.push((format!("{m}_length[{side}]"), SensorKind::Length));
            out.push((format!("{m}_tension[{side}]"), SensorKind::Tension));
        }
    }
    out
}

/// Every biped muscle, flattened (`hip_flexor[L]`, ...).
pub(crate) fn muscles() -> Vec<String> {
    SIDES
        .iter()
        .flat_map(|side| MUSCLES.iter().map(move |m| format!("{m}[{side}]")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    // NOTE: these lists must match spinal_body::sensor_names()/muscle_names(); the root crate,
    // which depends on both, holds the test that compares them.
    #[test]
    fn counts_and_examples() {
        let s = sensors();
        assert_eq!(s.len(), 2 * (8 + 12));
        assert!(s
            .iter()
            .any(|(n, k)| n == "heel_contact[L]" && *k == SensorKind::Force));
        assert!(s.iter().any(|(n, _)| n == "hip_flexor_length[R]"));
        let m = muscles();
        assert_eq!(m.len(), 12);
        assert!(m.contains(&"ankle_plantarflexor[R]".to_string()));
        let mut dedup = s.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        dedup.sort();
        dedup.dedup();
        assert_eq!(dedup.len(), s.len());
    }
}

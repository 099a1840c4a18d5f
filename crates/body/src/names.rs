//! Sensor and muscle names and their typed ids. The lists are static: they do not depend on
//! a body file or a world, so the language's checker can use them.
//!
//! Order (the index of an id): kind-major, left before right. Sensors: `heel_contact`,
//! `toe_contact`, `hip_angle`, `knee_angle`, `ankle_angle`, `hip_velocity`, `knee_velocity`,
//! `ankle_velocity`, then `<m>_length` for each muscle, then `<m>_tension` for each muscle.

/// A leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Side {
    /// Left leg.
    L,
    /// Right leg.
    R,
}

impl Side {
    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::L, Side::R];

    /// `L` or `R`.
    pub fn as_str(self) -> &'static str {
        match self {
            Side::L => "L",
            Side::R => "R",
        }
    }

    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

/// The six muscles of a leg, in canonical order.
pub const MUSCLE_KINDS: [&str; 6] = [
    "hip_flexor",
    "hip_extensor",
    "knee_flexor",
    "knee_extensor",
    "ankle_dorsiflexor",
    "ankle_plantarflexor",
];

/// What a sensor measures, with its SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SensorKind {
    /// Contact force, N.
    Force,
    /// Joint angle, rad.
    Angle,
    /// Joint angular velocity, rad/s.
    Velocity,
    /// Muscle path length, m.
    Length,
    /// Muscle tension, N.
    Tension,
}

/// What a sensor reads, resolved from its id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Quantity {
    HeelContact,
    ToeContact,
    /// Joint 0 hip, 1 knee, 2 ankle.
    Angle(usize),
    Velocity(usize),
    MuscleLength(usize),
    MuscleTension(usize),
}

const BASE: [(&str, SensorKind); 8] = [
    ("heel_contact", SensorKind::Force),
    ("toe_contact", SensorKind::Force),
    ("hip_angle", SensorKind::Angle),
    ("knee_angle", SensorKind::Angle),
    ("ankle_angle", SensorKind::Angle),
    ("hip_velocity", SensorKind::Velocity),
    ("knee_velocity", SensorKind::Velocity),
    ("ankle_velocity", SensorKind::Velocity),
];

/// Number of sensor quantities per side.
pub(crate) const PER_SIDE: usize = BASE.len() + 2 * MUSCLE_KINDS.len();
/// Total number of sensors.
pub(crate) const NUM_SENSORS: usize = 2 * PER_SIDE;
/// Total number of muscles.
pub(crate) const NUM_MUSCLES: usize = 2 * MUSCLE_KINDS.len();

/// A sensor of the biped, by index into [`sensor_names`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SensorId(pub(crate) u16);

/// A muscle of the biped, by index into [`muscle_names`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct MuscleId(pub(crate) u16);

fn quantity_name(q: usize) -> (String, SensorKind) {
    if q < BASE.len() {
        (BASE[q].0.to_string(), BASE[q].1)
    } else if q < BASE.len() + MUSCLE_KINDS.len() {
        (
            format!("{}_length", MUSCLE_KINDS[q - BASE.len()]),
            SensorKind::Length,
        )
    } else {
        let m = q - BASE.len() - MUSCLE_KINDS.len();
        (format!("{}_tension", MUSCLE_KINDS[m]), SensorKind::Tension)
    }
}

impl SensorId {
    /// Every sensor id, in index order.
    pub fn all() -> impl Iterator<Item = SensorId> {
        (0..NUM_SENSORS as u16).map(SensorId)
    }

    /// Resolves a flattened name such as `heel_contact[L]`.
    pub fn from_name(name: &str) -> Option<SensorId> {
        SensorId::all().find(|id| id.name() == name)
    }

    /// The sensor for a quantity name (e.g. `knee_angle`) and side.
    pub fn of(quantity: &str, side: Side) -> Option<SensorId> {
        (0..PER_SIDE)
            .find(|&q| quantity_name(q).0 == quantity)
            .map(|q| SensorId((q * 2 + side.index()) as u16))
    }

    /// The flattened name, e.g. `heel_contact[L]`.
    pub fn name(self) -> String {
        let (n, _) = quantity_name(self.0 as usize / 2);
        format!("{n}[{}]", self.side().as_str())
    }

    /// What it measures.
    pub fn kind(self) -> SensorKind {
        quantity_name(self.0 as usize / 2).1
    }

    /// The leg it belongs to.
    pub fn side(self) -> Side {
        Side::BOTH[self.0 as usize % 2]
    }

    /// Index into [`sensor_names`].
    pub fn index(self) -> usize {
        self.0 as usize
    }

    pub(crate) fn quantity(self) -> Quantity {
        let q = self.0 as usize / 2;
        let nm = MUSCLE_KINDS.len();
        let side = self.0 as usize % 2;
        match q {
            0 => Quantity::HeelContact,
            1 => Quantity::ToeContact,
            2..=4 => Quantity::Angle(q - 2),
            5..=7 => Quantity::Velocity(q - 5),
            _ if q < 8 + nm => Quantity::MuscleLength(MuscleId::index_of(q - 8, side)),
            _ => Quantity::MuscleTension(MuscleId::index_of(q - 8 - nm, side)),
        }
    }
}

impl MuscleId {
    /// Every muscle id, in index order.
    pub fn all() -> impl Iterator<Item = MuscleId> {
        (0..NUM_MUSCLES as u16).map(MuscleId)
    }

    /// Resolves a flattened name such as `hip_flexor[R]`.
    pub fn from_name(name: &str) -> Option<MuscleId> {
        MuscleId::all().find(|id| id.name() == name)
    }

    /// The muscle of a kind (e.g. `knee_extensor`) on a side.
    pub fn of(kind: &str, side: Side) -> Option<MuscleId> {
        MUSCLE_KINDS
            .iter()
            .position(|k| *k == kind)
            .map(|k| MuscleId(MuscleId::index_of(k, side.index()) as u16))
    }

    fn index_of(kind: usize, side: usize) -> usize {
        kind * 2 + side
    }

    /// The flattened name, e.g. `hip_flexor[R]`.
    pub fn name(self) -> String {
        format!("{}[{}]", self.kind(), self.side().as_str())
    }

    /// The muscle kind, e.g. `hip_flexor`.
    pub fn kind(self) -> &'static str {
        MUSCLE_KINDS[self.0 as usize / 2]
    }

    pub(crate) fn kind_index(self) -> usize {
        self.0 as usize / 2
    }

    /// The leg it belongs to.
    pub fn side(self) -> Side {
        Side::BOTH[self.0 as usize % 2]
    }

    /// Index into [`muscle_names`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Every sensor's flattened name and kind, in [`SensorId`] index order.
pub fn sensor_names() -> Vec<(String, SensorKind)> {
    SensorId::all().map(|id| (id.name(), id.kind())).collect()
}

/// Every muscle's flattened name, in [`MuscleId`] index order.
pub fn muscle_names() -> Vec<String> {
    MuscleId::all().map(MuscleId::name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        let names = sensor_names();
        assert_eq!(names.len(), 40);
        for (i, (n, k)) in names.iter().enumerate() {
            let id = SensorId::from_name(n).unwrap();
            assert_eq!(id.index(), i);
            assert_eq!(id.kind(), *k);
        }
        let mut sorted: Vec<_> = names.iter().map(|n| n.0.clone()).collect();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), 40);
        assert_eq!(muscle_names().len(), 12);
        assert!(names
            .iter()
            .any(|n| n.0 == "ankle_plantarflexor_tension[R]"));
        assert_eq!(
            SensorId::from_name("hip_angle[L]"),
            SensorId::of("hip_angle", Side::L)
        );
        assert_eq!(
            MuscleId::from_name("knee_extensor[R]"),
            MuscleId::of("knee_extensor", Side::R)
        );
        assert_eq!(SensorId::from_name("hip_angle[X]"), None);
    }

    #[test]
    fn quantities_point_at_the_right_muscle() {
        let id = SensorId::from_name("knee_extensor_tension[R]").unwrap();
        let m = MuscleId::from_name("knee_extensor[R]").unwrap();
        assert_eq!(id.quantity(), Quantity::MuscleTension(m.index()));
        let id = SensorId::from_name("hip_flexor_length[L]").unwrap();
        let m = MuscleId::from_name("hip_flexor[L]").unwrap();
        assert_eq!(id.quantity(), Quantity::MuscleLength(m.index()));
    }
}

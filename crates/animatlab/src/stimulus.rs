//! AnimatLab's current stimuli in time, as the clock's `window` and `pulses` of spinal.
//!
//! AnimatLab's engine (`CurrentStimulus::StepSimulation`) runs every current stimulus,
//! tonic, repetitive or burst, through the same two timers while it is active: bursts of
//! `BurstOnDuration` every `BurstOnDuration + BurstOffDuration`, at `CurrentBurstOff`
//! between them, and within a burst cycles of `CycleOnDuration` at `CurrentOn` and
//! `CycleOffDuration` at `CurrentOff`, restarting with every burst. The stimulus type only
//! changes what `AlwaysActive` does: a tonic one then never ends its cycle or burst, a
//! repetitive one never ends its burst. The GUI writes a tonic stimulus's durations as its
//! whole window, so that it is one constant current.
//!
//! A stimulus becomes one to three clock bindings, whose currents add: a constant current
//! over its window (`window`), and a train of pulses on top of it (`pulses`). What that
//! cannot say, bursts with cycles inside them, is reported instead. With a zero off time
//! AnimatLab drops the current for one step at each turn; that step is not imported.

/// The timers and currents of one stimulus (s and A).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Timing {
    pub(crate) cycle_on: f64,
    pub(crate) cycle_off: f64,
    pub(crate) burst_on: f64,
    pub(crate) burst_off: f64,
    pub(crate) on: f64,
    pub(crate) off: f64,
    pub(crate) burst_off_current: f64,
}

/// A part of a stimulus: `current` from `start` to `end`, or as a train of pulses of
/// `width` every `period` from `start` when `train` is `Some((period, width))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Piece {
    pub(crate) start: f64,
    pub(crate) end: f64,
    pub(crate) current: f64,
    pub(crate) train: Option<(f64, f64)>,
}

/// The parts of a stimulus active from `start` to `end` (s), in order: the constant first.
/// `Err` says why it cannot be imported. Parts of zero current are left out.
pub(crate) fn pieces(t: &Timing, start: f64, end: f64) -> Result<Vec<Piece>, String> {
    let len = end - start;
    let tol = if len.is_finite() {
        1e-9 * len.abs().max(1.0)
    } else {
        0.0
    };
    for (what, v) in [
        ("cycle on", t.cycle_on),
        ("cycle off", t.cycle_off),
        ("burst on", t.burst_on),
        ("burst off", t.burst_off),
    ] {
        // Infinite: a timer that never turns (`AlwaysActive`).
        if v.is_nan() || v < 0.0 {
            return Err(format!("a {what} duration of {v} s"));
        }
    }
    for (what, v) in [
        ("on", t.on),
        ("off", t.off),
        ("burst off", t.burst_off_current),
    ] {
        // Written in nA, the number must stay a number.
        if !(v * 1e9).is_finite() {
            return Err(format!("an {what} current of {v} A"));
        }
    }
    // Whether each timer turns within the window.
    let cycles = t.cycle_off > 0.0 && t.cycle_on < len - tol;
    let bursts = t.burst_off > 0.0 && t.burst_on < len - tol;
    let cycles_in_bursts = cycles && (!bursts || t.cycle_on < t.burst_on - tol);
    if (cycles || bursts) && (t.cycle_on <= 0.0 || t.burst_on <= 0.0) {
        return Err("an on duration of zero".into());
    }
    let period = t.cycle_on + t.cycle_off;
    // Back-to-back bursts restart the cycle: harmless only on a whole number of cycles.
    if cycles_in_bursts && !bursts && t.burst_on < len - tol {
        let n = t.burst_on / period;
        if (n - n.round()).abs() > 1e-9 {
            return Err(format!(
                "cycles of {} s restarted by every burst of {} s",
                fmt(period),
                fmt(t.burst_on)
            ));
        }
    }
    let (base, top, train) = match (cycles_in_bursts, bursts) {
        (false, false) => (0.0, t.on, None),
        (true, false) => (t.off, t.on - t.off, Some((period, t.cycle_on))),
        (false, true) => (
            t.burst_off_current,
            t.on - t.burst_off_current,
            Some((t.burst_on + t.burst_off, t.burst_on)),
        ),
        (true, true) => {
            return Err(format!(
                "bursts of {} s with on/off cycles of {} s inside them",
                fmt(t.burst_on),
                fmt(period)
            ))
        }
    };
    let piece = |current, train| Piece {
        start,
        end,
        current,
        train,
    };
    Ok([piece(base, None), piece(top, train)]
        .into_iter()
        .filter(|p| p.current != 0.0)
        .collect())
}

fn fmt(v: f64) -> String {
    crate::assemble::fmt_num(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn timing(cycle: (f64, f64), burst: (f64, f64), currents: (f64, f64, f64)) -> Timing {
        Timing {
            cycle_on: cycle.0,
            cycle_off: cycle.1,
            burst_on: burst.0,
            burst_off: burst.1,
            on: currents.0,
            off: currents.1,
            burst_off_current: currents.2,
        }
    }

    #[test]
    fn a_tonic_stimulus_as_the_gui_writes_it_is_one_constant() {
        // The SpikingChemicalSynapses sample: 30 nA from 0.04 to 0.14 s.
        let t = timing((0.1, 0.0), (0.1, 0.0), (30e-9, 0.0, 0.0));
        let p = pieces(&t, 0.04, 0.14).unwrap();
        assert_eq!(
            p,
            [Piece {
                start: 0.04,
                end: 0.14,
                current: 30e-9,
                train: None
            }]
        );
    }

    #[test]
    fn a_repetitive_stimulus_is_a_train_on_its_off_current() {
        let t = timing((0.05, 0.15), (10.0, 0.0), (2e-9, 0.5e-9, 0.0));
        let p = pieces(&t, 1.0, 5.0).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!((p[0].current, p[0].train), (0.5e-9, None));
        assert_eq!(p[1].train, Some((0.2, 0.05)));
        assert!((p[1].current - 1.5e-9).abs() < 1e-18);
        // With no off current, the train alone.
        let t = timing((0.05, 0.15), (10.0, 0.0), (2e-9, 0.0, 0.0));
        assert_eq!(pieces(&t, 1.0, 5.0).unwrap().len(), 1);
    }

    #[test]
    fn bursts_without_cycles_inside_are_a_train_of_bursts() {
        let t = timing((1.0, 0.0), (0.3, 0.7), (2e-9, 0.0, -1e-9));
        let p = pieces(&t, 0.0, 10.0).unwrap();
        assert_eq!((p[0].current, p[0].train), (-1e-9, None));
        assert_eq!(p[1].train, Some((1.0, 0.3)));
        assert!((p[1].current - 3e-9).abs() < 1e-18);
    }

    #[test]
    fn what_a_window_and_a_train_cannot_say_is_refused() {
        // Cycles inside bursts.
        let t = timing((0.01, 0.01), (0.3, 0.7), (2e-9, 0.0, 0.0));
        assert!(pieces(&t, 0.0, 10.0).unwrap_err().contains("inside them"));
        // Cycles restarted off their period by back-to-back bursts.
        let t = timing((0.03, 0.02), (0.12, 0.0), (2e-9, 0.0, 0.0));
        assert!(pieces(&t, 0.0, 10.0).unwrap_err().contains("restarted"));
        // ... but on a whole number of cycles the restart changes nothing.
        let t = timing((0.03, 0.02), (0.1, 0.0), (2e-9, 0.0, 0.0));
        assert_eq!(pieces(&t, 0.0, 10.0).unwrap()[0].train, Some((0.05, 0.03)));
        let t = timing((0.0, 0.1), (10.0, 0.0), (2e-9, 0.0, 0.0));
        assert!(pieces(&t, 0.0, 1.0).is_err());
        let t = timing((f64::NAN, 0.1), (10.0, 0.0), (2e-9, 0.0, 0.0));
        assert!(pieces(&t, 0.0, 1.0).is_err());
        let t = timing((1.0, 0.0), (0.3, 0.7), (2e-9, 0.0, 1e300));
        assert!(pieces(&t, 0.0, 10.0)
            .unwrap_err()
            .contains("burst off current"));
    }
}

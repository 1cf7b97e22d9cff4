//! One control tick of the lockstep loop in one native call: everything between two
//! physics steps, without Python.
//!
//! A [`TickKernel`] is configured once per trial with [`RawView`]s of MuJoCo's arrays
//! and, for each tick at `t`:
//!
//! 1. gathers the sensed true values from the views (`sensed`), and reads them through
//!    its [`SensorBank`] (saturation, quantisation, latency) with the next row of the
//!    noise drawn before the run (the Python sensor model's generator, drawn in one
//!    block: the same numbers, as the generator serves that sensor alone);
//! 2. hands the reading and the newest visible camera sample to the [`TickLaw`] (the
//!    controller's update and the trial's stop rule), which writes the command; a tick
//!    the controller refuses keeps the previous tick's command (zero before the first),
//!    or with [`RefusalHold::Plant`] the command the plant holds now (the targets' values);
//! 3. records row `k`: `t` (s), the law's phase index, the `recorded` true values, the
//!    command, the reading, the camera sample (NaN when none) and the law's own
//!    `extra_width` values (its reference, say);
//!
//! A kernel built with [`TickKernel::with_options`] may read more sensor banks after the
//! first ([`ExtraBank`]: their own channels and noise rows; a tick's reading is the first
//! bank's then each extra bank's, in order) and scale the command it writes into the plant
//! by a gain ([`KernelOptions::command_gain`]: the motors' torque per commanded torque; the
//! record keeps the command as computed).
//!
//! and, on the loop's verdict ([`TickKernel::complete`]), publishes the command (or holds
//! the published one after an overrun), pushes it into the command delay line of
//! `delay_ticks` periods, and writes what comes out into the `command` targets (MuJoCo's
//! `ctrl`): before the physics that follows the tick. Nothing allocates after
//! construction.

use crate::delay_line::Sample;
use crate::error::{Result, RtloopError};
use crate::mj_stepper::RawView;
use crate::sensor_bank::SensorBank;
use crate::task::Verdict;

/// One float of one view: `views[view][index]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Gather {
    pub view: usize,
    pub index: usize,
}

/// What a [`TickLaw`] made of a tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LawTick {
    /// The command was written.
    Computed,
    /// The controller refused the tick (the law keeps why): the kernel holds a command.
    Refused,
    /// The controller could not start (the law keeps why): the loop makes a safe stop.
    Failed,
}

/// The code of the [`RtloopError::TaskFailed`] of a [`LawTick::Failed`].
pub const LAW_FAILED_CODE: u32 = 3;

/// Which command a refused tick keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RefusalHold {
    /// The previous tick's (zero before the first).
    Last,
    /// What the plant holds now: the command targets' values.
    Plant,
}

/// The controller's side of a tick (implemented per strategy in `regrasp-control`).
pub trait TickLaw {
    /// The controller's update at `t_ns` from `reading` (the sensor bank's visible
    /// sample) and `camera` (the newest visible estimate), writing `command`.
    fn tick(&mut self, t_ns: i64, reading: &[f64], camera: Option<Sample<'_>>, command: &mut [f64]) -> LawTick;
    /// The controller's phase after the tick, as its index.
    fn phase_index(&self) -> u8;
    /// Whether the trial ends after this tick (its stop rule) at `t_ns`, `t` in s.
    fn finished(&mut self, t_ns: u64, t: f64) -> bool;
    /// The law's own values of the record row (`KernelSpec::extra_width` of them).
    fn record(&self, out: &mut [f64]) {
        out.fill(f64::NAN);
    }
}

/// A kernel's wiring (module docs).
#[derive(Debug)]
pub struct KernelSpec {
    pub views: Vec<RawView>,
    pub sensed: Vec<Gather>,
    pub bank: SensorBank,
    /// Pre-drawn noise, one row of `bank.width()` a tick; empty: the bank draws none.
    pub noise: Vec<f64>,
    pub command: Vec<Gather>,
    pub delay_ticks: usize,
    pub recorded: Vec<Gather>,
    pub camera_width: usize,
    pub extra_width: usize,
    pub refusal: RefusalHold,
    /// Rows of the record: the most ticks of a run.
    pub capacity: usize,
}

/// A sensor bank read after the kernel's first (module docs): its `sensed` true values,
/// its `bank`, its pre-drawn `noise` (one row of `bank.width()` a tick; empty: none).
#[derive(Debug)]
pub struct ExtraBank {
    pub sensed: Vec<Gather>,
    pub bank: SensorBank,
    pub noise: Vec<f64>,
}

/// What [`TickKernel::with_options`] adds to a [`KernelSpec`] (module docs).
#[derive(Debug)]
pub struct KernelOptions {
    pub banks: Vec<ExtraBank>,
    /// The factor of every command value written into the plant (finite).
    pub command_gain: f64,
}

impl Default for KernelOptions {
    fn default() -> Self {
        Self { banks: Vec::new(), command_gain: 1.0 }
    }
}

/// An extra bank's state in a kernel: its spec, its truth buffer, its next noise row.
#[derive(Debug)]
struct BankStage {
    spec: ExtraBank,
    truth: Vec<f64>,
    noise_next: usize,
}

/// The native control tick (module docs).
#[derive(Debug)]
pub struct TickKernel {
    spec: KernelSpec,
    extra: Vec<BankStage>,
    /// The readings of all banks, one after the other (used with extra banks only).
    reading: Vec<f64>,
    command_gain: f64,
    /// The command as the plant gets it (with a gain other than 1).
    scaled: Vec<f64>,
    truth: Vec<f64>,
    noise: Vec<f64>,
    noise_next: usize,
    pending: Vec<f64>,
    last: Vec<f64>,
    published: Option<usize>,
    /// `delay_ticks` commands in flight (a ring), each Some once a command entered.
    line: Vec<f64>,
    line_full: Vec<bool>,
    line_head: usize,
    published_values: Vec<f64>,
    rows: Vec<f64>,
    row_width: usize,
    ticks: usize,
}

impl TickKernel {
    pub fn new(spec: KernelSpec) -> Result<Self> {
        Self::with_options(spec, KernelOptions::default())
    }

    /// A kernel with extra sensor banks and a command gain (module docs).
    pub fn with_options(mut spec: KernelSpec, options: KernelOptions) -> Result<Self> {
        for (name, gathers) in [("sensed", &spec.sensed), ("command", &spec.command), ("recorded", &spec.recorded)] {
            check_gathers(name, gathers, &spec.views)?;
        }
        check_bank("sensed", &spec.sensed, &spec.bank, &spec.noise)?;
        for extra in &options.banks {
            check_gathers("banks' sensed", &extra.sensed, &spec.views)?;
            check_bank("banks' sensed", &extra.sensed, &extra.bank, &extra.noise)?;
        }
        if !options.command_gain.is_finite() {
            let value = options.command_gain;
            return Err(RtloopError::InvalidFloat { name: "command_gain", value, requirement: "finite" });
        }
        if options.command_gain != 1.0 && spec.refusal == RefusalHold::Plant {
            // The plant holds the scaled command: it is not the command to record.
            return Err(RtloopError::InvalidValue {
                name: "refusal",
                value: 1,
                requirement: "'last' with a command gain other than 1",
            });
        }
        crate::error::positive_ns("capacity", spec.capacity as u64)?;
        let width = spec.bank.width();
        let extra: Vec<BankStage> = options
            .banks
            .into_iter()
            .map(|e| BankStage { truth: vec![0.0; e.bank.width()], spec: e, noise_next: 0 })
            .collect();
        let reading_width = width + extra.iter().map(|e| e.truth.len()).sum::<usize>();
        let c = spec.command.len();
        let row_width = 2 + spec.recorded.len() + c + reading_width + spec.camera_width + spec.extra_width;
        Ok(Self {
            extra,
            reading: vec![0.0; reading_width],
            command_gain: options.command_gain,
            scaled: vec![0.0; c],
            truth: vec![0.0; width],
            noise: core::mem::take(&mut spec.noise),
            noise_next: 0,
            pending: vec![0.0; c],
            last: vec![0.0; c],
            published: None,
            line: vec![0.0; spec.delay_ticks * c],
            line_full: vec![false; spec.delay_ticks],
            line_head: 0,
            published_values: vec![0.0; c],
            rows: vec![f64::NAN; spec.capacity * row_width],
            row_width,
            ticks: 0,
            spec,
        })
    }

    /// The command a tick refused before any was computed keeps under
    /// [`RefusalHold::Last`] (zero unless set): what the plant holds at the start.
    pub fn set_initial_command(&mut self, command: &[f64]) -> Result<()> {
        if command.len() != self.last.len() {
            return Err(RtloopError::WidthMismatch {
                name: "initial command",
                expected: self.last.len(),
                got: command.len(),
            });
        }
        if self.ticks == 0 {
            self.last.copy_from_slice(command);
        }
        Ok(())
    }

    /// Ticks run so far.
    pub fn ticks(&self) -> usize {
        self.ticks
    }

    /// Values a record row holds (module docs, step 3).
    pub fn row_width(&self) -> usize {
        self.row_width
    }

    /// The rows of the ticks run so far, row-major.
    pub fn rows(&self) -> &[f64] {
        &self.rows[..self.ticks * self.row_width]
    }

    /// Tick `k` at `t_ns` (steps 1-3 of the module docs); true ends the run after it.
    pub fn tick(&mut self, t_ns: u64, law: &mut dyn TickLaw, camera: Option<Sample<'_>>) -> Result<bool> {
        if self.ticks == self.spec.capacity {
            return Err(RtloopError::CapacityExceeded { name: "the record's rows", capacity: self.spec.capacity });
        }
        let s = &self.spec;
        for (value, g) in self.truth.iter_mut().zip(&s.sensed) {
            *value = s.views[g.view].get(g.index);
        }
        let noise = noise_row(&self.noise, &mut self.noise_next, s.bank.width())?;
        let first = self.spec.bank.read(t_ns, &self.truth, noise)?;
        let reading: &[f64] = if self.extra.is_empty() {
            first
        } else {
            let (head, mut rest) = self.reading.split_at_mut(first.len());
            head.copy_from_slice(first);
            for stage in &mut self.extra {
                for (value, g) in stage.truth.iter_mut().zip(&stage.spec.sensed) {
                    *value = self.spec.views[g.view].get(g.index);
                }
                let noise = noise_row(&stage.spec.noise, &mut stage.noise_next, stage.truth.len())?;
                let read = stage.spec.bank.read(t_ns, &stage.truth, noise)?;
                let (out, tail) = rest.split_at_mut(read.len());
                out.copy_from_slice(read);
                rest = tail;
            }
            &self.reading
        };
        let t_signed = t_ns.min(i64::MAX as u64) as i64;
        match law.tick(t_signed, reading, camera, &mut self.pending) {
            LawTick::Computed => {}
            LawTick::Refused if self.spec.refusal == RefusalHold::Last => self.pending.copy_from_slice(&self.last),
            LawTick::Refused => {
                for (out, g) in self.pending.iter_mut().zip(&self.spec.command) {
                    *out = self.spec.views[g.view].get(g.index);
                }
            }
            LawTick::Failed => return Err(RtloopError::TaskFailed { code: LAW_FAILED_CODE }),
        }
        self.last.copy_from_slice(&self.pending);
        let t = t_ns as f64 * 1e-9;
        let row = &mut self.rows[self.ticks * self.row_width..(self.ticks + 1) * self.row_width];
        row[0] = t;
        row[1] = f64::from(law.phase_index());
        let (recorded, rest) = row[2..].split_at_mut(self.spec.recorded.len());
        for (out, g) in recorded.iter_mut().zip(&self.spec.recorded) {
            *out = self.spec.views[g.view].get(g.index);
        }
        let (command, rest) = rest.split_at_mut(self.pending.len());
        command.copy_from_slice(&self.pending);
        let (read, rest) = rest.split_at_mut(reading.len());
        read.copy_from_slice(reading);
        let (seen, extra) = rest.split_at_mut(self.spec.camera_width);
        match camera {
            Some(sample) if sample.values.len() == seen.len() => seen.copy_from_slice(sample.values),
            _ => seen.fill(f64::NAN),
        }
        law.record(extra);
        self.ticks += 1;
        Ok(law.finished(t_ns, t))
    }

    /// The loop's verdict on the tick just run: publish (or hold), then the delay line,
    /// then the plant's command (module docs).
    pub fn complete(&mut self, verdict: Verdict) {
        if verdict == Verdict::Apply {
            self.published_values.copy_from_slice(&self.pending);
            self.published = Some(self.ticks);
        }
        let c = self.pending.len();
        let has = self.published.is_some();
        if self.spec.delay_ticks == 0 {
            if has {
                write(&self.spec, self.command_gain, &mut self.scaled, &self.published_values);
            }
            return;
        }
        let head = self.line_head;
        let slot = &mut self.line[head * c..(head + 1) * c];
        if self.line_full[head] {
            write(&self.spec, self.command_gain, &mut self.scaled, slot);
        }
        slot.copy_from_slice(&self.published_values);
        self.line_full[head] = has;
        self.line_head = (head + 1) % self.spec.delay_ticks;
    }
}

/// `command` into the plant, each value times `gain` (through `scaled`) unless it is 1.
fn write(spec: &KernelSpec, gain: f64, scaled: &mut [f64], command: &[f64]) {
    let command = if gain == 1.0 {
        command
    } else {
        for (out, &value) in scaled.iter_mut().zip(command) {
            *out = value * gain;
        }
        &*scaled
    };
    for (&value, g) in command.iter().zip(&spec.command) {
        spec.views[g.view].set(g.index, value);
    }
}

/// The next row of the pre-drawn `noise` of a bank of `width` (None when it has none).
fn noise_row<'a>(noise: &'a [f64], next: &mut usize, width: usize) -> Result<Option<&'a [f64]>> {
    if noise.is_empty() {
        return Ok(None);
    }
    let start = *next * width;
    if start + width > noise.len() {
        let capacity = noise.len() / width;
        return Err(RtloopError::CapacityExceeded { name: "the pre-drawn noise rows", capacity });
    }
    *next += 1;
    Ok(Some(&noise[start..start + width]))
}

/// A bank's `sensed` values and `noise` rows fit its width (`name` the sensed values').
fn check_bank(name: &'static str, sensed: &[Gather], bank: &SensorBank, noise: &[f64]) -> Result<()> {
    let width = bank.width();
    if sensed.len() != width {
        return Err(RtloopError::WidthMismatch { name, expected: width, got: sensed.len() });
    }
    if noise.len() % width != 0 {
        return Err(RtloopError::WidthMismatch { name: "noise row", expected: width, got: noise.len() % width });
    }
    Ok(())
}

fn check_gathers(name: &'static str, gathers: &[Gather], views: &[RawView]) -> Result<()> {
    for g in gathers {
        let Some(view) = views.get(g.view) else {
            return Err(RtloopError::InvalidValue { name, value: g.view as u64, requirement: "a view's index" });
        };
        if g.index >= view.len() {
            return Err(RtloopError::InvalidValue { name, value: g.index as u64, requirement: "within its view" });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor_bank::NoiseAt;

    /// Commands `t` (ms) a tick, refuses at 3 ms; ends at 5 ms.
    struct Clocked;
    impl TickLaw for Clocked {
        fn tick(&mut self, t_ns: i64, _: &[f64], _: Option<Sample<'_>>, command: &mut [f64]) -> LawTick {
            if t_ns == 3_000_000 {
                return LawTick::Refused;
            }
            command[0] = t_ns as f64 * 1e-6;
            LawTick::Computed
        }
        fn phase_index(&self) -> u8 {
            7
        }
        fn finished(&mut self, t_ns: u64, _: f64) -> bool {
            t_ns >= 5_000_000
        }
    }

    fn kernel(state: &mut [f64; 2], delay_ticks: usize, refusal: RefusalHold) -> TickKernel {
        // View 0: the truth (one joint), view 1: the plant's command.
        let (truth, ctrl) = state.split_at_mut(1);
        let views = unsafe { vec![RawView::new(truth.as_mut_ptr(), 1), RawView::new(ctrl.as_mut_ptr(), 1)] };
        let bank = SensorBank::new(&[0.5], f64::INFINITY, NoiseAt::Counts, 0, 1).unwrap();
        TickKernel::new(KernelSpec {
            views,
            sensed: vec![Gather { view: 0, index: 0 }],
            bank,
            noise: vec![0.4; 8],
            command: vec![Gather { view: 1, index: 0 }],
            delay_ticks,
            recorded: vec![Gather { view: 0, index: 0 }],
            camera_width: 1,
            extra_width: 0,
            refusal,
            capacity: 8,
        })
        .unwrap()
    }

    #[test]
    fn a_command_acts_after_the_delay_and_a_refused_tick_keeps_the_last() {
        let mut state = [0.8, -1.0];
        let mut k = kernel(&mut state, 2, RefusalHold::Last);
        let mut plant = Vec::new();
        for tick in 0..6u64 {
            let end = k.tick(tick * 1_000_000, &mut Clocked, None).unwrap();
            k.complete(if tick == 4 { Verdict::Hold } else { Verdict::Apply });
            // SAFETY: no tick runs while the state is read.
            plant.push(unsafe { *std::ptr::addr_of!(state[1]) });
            assert_eq!(end, tick == 5);
        }
        // Two ticks of delay (the plant keeps its -1 meanwhile); tick 3 refused: 2 again;
        // tick 4 overran under a holding policy: the published 2 once more.
        assert_eq!(plant, [-1.0, -1.0, 0.0, 1.0, 2.0, 2.0]);
        let rows = k.rows();
        assert_eq!(k.row_width(), 6);
        // t, phase, recorded truth, command, reading (0.8 / 0.5 = 1.6 -> 2 counts, + round(0.4) = 0), camera.
        assert_eq!(&rows[6..11], &[1e-3, 7.0, 0.8, 1.0, 1.0]);
        assert!(rows[11].is_nan());
        assert_eq!(rows[3 * 6 + 3], 2.0, "the refused tick records the command it kept");
    }

    #[test]
    fn an_extra_bank_reads_after_the_first_and_the_plant_gets_the_command_times_its_gain() {
        // View 0: the truth (two values), view 1: the plant's command.
        let mut truth = [0.8, 2.6];
        let mut ctrl = [0.0];
        let views = unsafe { vec![RawView::new(truth.as_mut_ptr(), 2), RawView::new(ctrl.as_mut_ptr(), 1)] };
        let spec = KernelSpec {
            views,
            sensed: vec![Gather { view: 0, index: 0 }],
            bank: SensorBank::new(&[0.5], f64::INFINITY, NoiseAt::Counts, 0, 1).unwrap(),
            noise: Vec::new(),
            command: vec![Gather { view: 1, index: 0 }],
            delay_ticks: 0,
            recorded: Vec::new(),
            camera_width: 0,
            extra_width: 0,
            refusal: RefusalHold::Last,
            capacity: 4,
        };
        // The second bank: 2.6 at a resolution of 1 with noise at the signal, 0.6 then -0.6.
        let second = ExtraBank {
            sensed: vec![Gather { view: 0, index: 1 }],
            bank: SensorBank::new(&[1.0], f64::INFINITY, NoiseAt::Signal, 0, 1).unwrap(),
            noise: vec![0.6, -0.6],
        };
        let options = KernelOptions { banks: vec![second], command_gain: 0.5 };
        let mut k = TickKernel::with_options(spec, options).unwrap();
        assert_eq!(k.row_width(), 5, "t, phase, command, two readings");
        for tick in 0..2u64 {
            k.tick(tick * 1_000_000, &mut Clocked, None).unwrap();
            k.complete(Verdict::Apply);
        }
        // Readings: 0.8 / 0.5 -> 2 counts -> 1.0; round(2.6 + 0.6) = 3, round(2.6 - 0.6) = 2.
        assert_eq!(k.rows(), &[0.0, 7.0, 0.0, 1.0, 3.0, 1e-3, 7.0, 1.0, 1.0, 2.0]);
        // SAFETY: no tick runs while the state is read.
        assert_eq!(unsafe { *std::ptr::addr_of!(ctrl[0]) }, 0.5, "the command 1 times the gain");
        let err = k.tick(2_000_000, &mut Clocked, None).unwrap_err();
        assert_eq!(err.to_string(), "the pre-drawn noise rows: the loop was built for at most 2, all in use");
    }

    #[test]
    fn a_first_tick_refused_keeps_the_initial_command() {
        /// Refuses every tick.
        struct Refusing;
        impl TickLaw for Refusing {
            fn tick(&mut self, _: i64, _: &[f64], _: Option<Sample<'_>>, _: &mut [f64]) -> LawTick {
                LawTick::Refused
            }
            fn phase_index(&self) -> u8 {
                0
            }
            fn finished(&mut self, _: u64, _: f64) -> bool {
                false
            }
        }
        let mut state = [0.0, 9.0];
        let mut k = kernel(&mut state, 0, RefusalHold::Last);
        assert!(k.set_initial_command(&[1.0, 2.0]).is_err());
        k.set_initial_command(&[-4.0]).unwrap();
        k.tick(0, &mut Refusing, None).unwrap();
        assert_eq!(k.rows()[3], -4.0);
    }

    #[test]
    fn a_refused_tick_can_keep_what_the_plant_holds_and_the_record_is_bounded() {
        let mut state = [0.0, 9.0];
        let mut k = kernel(&mut state, 0, RefusalHold::Plant);
        for tick in 0..4u64 {
            k.tick(tick * 1_000_000, &mut Clocked, None).unwrap();
            k.complete(Verdict::Apply);
        }
        assert_eq!(k.rows()[3 * 6 + 3], 2.0);
        for tick in 4..8u64 {
            k.tick(tick * 1_000_000, &mut Clocked, None).unwrap();
        }
        let err = k.tick(8_000_000, &mut Clocked, None).unwrap_err();
        assert_eq!(err.to_string(), "the record's rows: the loop was built for at most 8, all in use");
    }
}

//! The backward run's fast path while the vehicle follows the trace: blocks of steps, the same
//! run as [`Drive::step`] would give, to the bit.
//!
//! - Pass 1 ([`chain`]) works out each step's chain from the wheels to the inverter, with the
//!   battery's limits open, a column per figure, up to the first step at which the motor's
//!   envelope or the tyres' grip binds (or may). No step depends on another here: the chain
//!   (`chassis::kinematics`) runs four consecutive steps to an AVX2 vector, and the motor map and the
//!   inverter four or eight steps a lane (`chain::map_columns`, over `runner::maps`), where the
//!   CPU has them.
//! - Pass 2 ([`battery`]) takes those steps one after the other: each step's battery limits,
//!   current and state, flows and books, up to the first step whose demand lies beyond the
//!   limits. Only the battery's recurrence links a step to the last; the rest of each step runs
//!   while it waits.
//! - Then the history, if the run keeps one, a column at a time.
//!
//! Both passes call the formulas `Ctx::evaluate`, `Pack::step` and `Runner::book` are made of
//! (`chassis::kinematics`, `components::battery::formulas`, `totals`), with a lane type of their own;
//! `run::follow_tests` holds the two paths to the same run, to the bit, and `run::paths_tests`
//! to the shares of steps each takes.
//!
//! The sums and the battery's state are held in locals and written back once per block. A block
//! whose sums come out non-finite is dropped whole, and its steps go one at a time through
//! [`Drive::step`], whose check names the step and the signal. A block that starts inside the
//! last one's rows (after a step [`Drive::step`] took on the trace) takes them up from there
//! ([`Span`]).

mod battery;
#[cfg(target_arch = "x86_64")]
mod books;
pub(super) mod chain;
mod maps;

use super::run::{Cache, State};
use super::{Electric, Traction};
use crate::chassis::Chassis;
use crate::components::battery::{Pack, Window};
use crate::components::inverter::Inverter;
use crate::quadrant::quadrant;
use crate::run::core::Core;
use crate::run::paths::{Choice, Kernel, Width};
use crate::run::prepared::PreparedCycle;
use battery::{Battery, FlowColumns, PackColumns};
use chain::ChainColumns;

/// Steps per block (at most): enough that what a block costs apart from its steps is small, few
/// enough that its columns stay in the CPU's first cache.
pub(crate) const BLOCK: usize = 128;

/// The fewest steps a block takes where the last ones ended early (see [`follow_in`]).
const SHORT_BLOCK: usize = 16;

/// What the block keeps from block to block of a run: its columns (made on its first block),
/// how its loops are compiled and how wide they run, how many steps the next block takes and
/// the battery's last window.
pub(crate) struct BlockCache {
    /// Whether the block takes steps at all (else every step goes one at a time).
    enabled: bool,
    columns: Option<Box<Columns>>,
    /// How the fast path's loops are compiled.
    pub(crate) kernel: Kernel,
    /// How many of a block's steps the fast path's first pass takes at once.
    pub(crate) width: Width,
    /// The most steps the next block takes (see `follow_in`).
    block_steps: usize,
    /// The battery's last window (see `Pack::window`), for the next block.
    window: Window,
}

impl BlockCache {
    /// The block as `paths` chooses it.
    pub(crate) fn new(paths: Choice) -> Self {
        BlockCache {
            enabled: paths.block,
            columns: None,
            kernel: paths.kernel,
            width: paths.width,
            block_steps: BLOCK,
            window: Window::NONE,
        }
    }

    /// The vehicle's parameters changed: the window and the chain's rows no longer hold.
    pub(crate) fn changed(&mut self) {
        self.window = Window::NONE;
        if let Some(c) = &mut self.columns {
            c.span = None;
        }
    }
}

impl Drop for BlockCache {
    fn drop(&mut self) {
        if let Some(columns) = self.columns.take() {
            Columns::give_back(columns);
        }
    }
}

/// A block's columns, kept by the runner from block to block.
#[derive(Debug, Clone, Default)]
pub(super) struct Columns {
    chain: ChainColumns,
    pack: PackColumns,
    flows: FlowColumns,
    /// The steps the chain's columns hold: see [`Span`].
    span: Option<Span>,
}

thread_local! {
    /// Columns that a finished run gave back, for the next run on this thread: a block's
    /// columns are about 24 KB, which would otherwise be allocated and zeroed for every run.
    static SPARE: std::cell::Cell<Option<Box<Columns>>> = const { std::cell::Cell::new(None) };
}

impl Columns {
    /// Columns for a run: those a finished run gave back, or new ones. What they hold from
    /// that run is never read: a block writes each row before it reads it, and the span that
    /// says which rows hold what goes with the run.
    fn take() -> Box<Columns> {
        let mut c = SPARE.with(|s| s.take()).unwrap_or_default();
        c.span = None;
        c
    }

    /// Gives a finished run's columns back for the next run on this thread.
    pub(super) fn give_back(columns: Box<Columns>) {
        SPARE.with(|s| s.set(Some(columns)));
    }
}

/// Which steps of which cycle a block's chain holds: `rows` of them from `first` on. Each step
/// along the trace starts at the trace's speed, so a row holds for as long as the run does;
/// after a step that [`Drive::step`] took on the trace (one at the charge limit, say), the
/// next block starts at the row after it instead of working the chain out again.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Span {
    /// The cycle's steps, by address (a runner drives one cycle, but this costs nothing).
    cycle: usize,
    first: usize,
    rows: usize,
    /// Whether the row after the last is one at which the motor's envelope or the tyres' grip
    /// binds (else the block ended there).
    bound: bool,
}

/// The index of the first item of `items` for which `test` holds, or their number. A test of
/// them all without an early exit comes first, which the compiler runs several items to an
/// instruction; the search only when one passes.
#[inline(always)]
pub(super) fn first_where<T: Copy>(items: &[T], test: impl Fn(T) -> bool) -> usize {
    if items.iter().fold(false, |any, &x| any | test(x)) {
        items.iter().position(|&x| test(x)).unwrap_or(items.len())
    } else {
        items.len()
    }
}

/// Follows the trace from `cycle.steps[first]` on for as long as the drive train delivers it,
/// in one block: see [`follow_in`].
pub(super) fn follow<M: Traction>(
    drive: &Electric<M>,
    ch: &Chassis,
    core: &mut Core,
    st: &mut State<M::Dynamics>,
    cache: &mut Cache,
    cycle: &PreparedCycle,
    first: usize,
) -> crate::Result<(usize, bool)> {
    // The DC machine's magnetic energy links each step to the last one's current: only a
    // machine with a map follows in blocks.
    let Some(motor) = drive.motor.map() else {
        return Ok((0, true));
    };
    if !cache.block.enabled {
        return Ok((0, true));
    }
    let b = Block {
        drive: &drive.battery,
        motor,
        inverter: &drive.inverter,
        ch,
    };
    match cache.block.kernel {
        Kernel::Portable => b.follow_in(core, st, cache, cycle, first),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Kernel::Avx2` is chosen only where the CPU has AVX2 (`Kernel::detect`).
        Kernel::Avx2(_) => unsafe { b.follow_avx2(core, st, cache, cycle, first) },
    }
}

/// What a block reads of the vehicle.
struct Block<'a> {
    drive: &'a Pack,
    motor: &'a crate::components::map_motor::MapMotor,
    inverter: &'a crate::table::Table1,
    ch: &'a Chassis,
}

impl Block<'_> {
    /// [`Block::follow_in`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn follow_avx2<D>(
        &self,
        core: &mut Core,
        st: &mut State<D>,
        cache: &mut Cache,
        cycle: &PreparedCycle,
        first: usize,
    ) -> crate::Result<(usize, bool)> {
        self.follow_in(core, st, cache, cycle, first)
    }

    /// Follows the trace from `cycle.steps[first]` on (step `first + 1` in messages) for as long
    /// as the drive train delivers it, in one block of at most [`BLOCK`] steps of one length. Returns
    /// how many steps it took, and whether it stopped before a step that [`Drive::step`] must
    /// take: one at which a limit binds (the motor's, the tyres', the battery's or the
    /// auxiliaries'), the first after a step that fell short of the trace, or one of a block
    /// whose figures came out non-finite.
    #[inline(always)]
    fn follow_in<D>(
        &self,
        core: &mut Core,
        st: &mut State<D>,
        cache: &mut Cache,
        cycle: &PreparedCycle,
        first: usize,
    ) -> crate::Result<(usize, bool)> {
        let motor = self.motor;
        // A step that does not start at the trace's speed has kinematics of its own.
        let (total, trace) = (cycle.steps.len(), &cycle.trace);
        let steps = cycle.steps.get(first..).unwrap_or_default();
        let Some(h) = trace.h.get(first).copied() else {
            return Ok((0, false));
        };
        // Totals already non-finite would make every block fall back.
        if steps.first().is_none_or(|s| s.v_start != core.v)
            || !core.totals.is_finite()
            || !st.pack.soc.is_finite()
        {
            return Ok((0, true));
        }
        // A block keeps to one step length, that of the battery's constants. (A NaN length
        // matches nothing, not even itself: its step goes one at a time.)
        let n = steps
            .len()
            .min(trace.len() - first)
            .min(cache.block.block_steps)
            .min(core.end.saturating_sub(first));
        let hs = &trace.h[first..first + n];
        let n = first_where(hs, |x| x != h);
        if n == 0 {
            return Ok((0, true));
        }
        let cols = &mut **cache.block.columns.get_or_insert_with(Columns::take);

        // Pass 1: the drive chain, unless the last block's holds these steps. (At most `BLOCK`
        // steps, which lets the compiler drop the columns' bounds checks.)
        let c = &mut cols.chain;
        let address = cycle.steps.as_ptr() as usize;
        // The rows to take, and whether the step after them must go through `Drive::step`.
        let (from, m, bound) = match cols.span {
            Some(s) if s.cycle == address && s.first < first && first < s.first + s.rows => {
                let from = first - s.first;
                let m = (s.rows - from).min(n);
                (from, m, s.bound && m == s.rows - from)
            }
            _ => {
                let inverter = Inverter::new(self.inverter);
                let hint = &mut cache.map_hint;
                let widths = (cache.block.kernel, cache.block.width);
                let rows = c.run(
                    &cache.chain,
                    motor,
                    inverter,
                    hint,
                    trace,
                    (first, n),
                    widths,
                );
                let bound = rows < n;
                cols.span = Some(Span {
                    cycle: address,
                    first,
                    rows,
                    bound,
                });
                (0, rows, bound)
            }
        };
        let from = from.min(BLOCK);
        let m = m.min(BLOCK - from);

        // Pass 2: the battery and the books, one step after the other.
        let pack: &Pack = self.drive;
        if cache.constants.h() != h {
            cache.constants = pack.constants(h);
            cache.block.window = Window::NONE;
        }
        let mut state = st.pack;
        let mut t = core.totals;
        let mut battery = Battery {
            pack,
            k: &cache.constants,
            aux_w: self.ch.aux_power_w,
            window: cache.block.window,
            width: cache.block.width,
            stretched: 0,
        };
        let record = core.recorder.history.is_some();
        let (p, out) = (&mut cols.pack, &mut cols.flows);
        let taken = battery
            .follow(c, from, m, &mut state, &mut t, record, p, out)
            .min(m);
        cache.block.window = battery.window;
        let (p, out) = (&cols.pack, &cols.flows);
        if !t.is_finite() || !state.soc.is_finite() {
            // `Drive::step` finds and names the first step at fault, one step at a time.
            return Ok((0, true));
        }
        let rec = &mut core.recorder;
        if let Some(hist) = &mut rec.history {
            // The steps recorded: every `save`-th, counting on from the last block, and the
            // cycle's last. Then each column at once (one reservation, one tight loop each).
            let mut pick = [0usize; BLOCK];
            let mut picked = 0;
            for j in 0..taken {
                rec.until_save -= 1;
                if rec.until_save == 0 || first + j + 1 == total {
                    rec.until_save = rec.save;
                    pick[picked] = j;
                    picked += 1;
                }
            }
            let pick = &pick[..picked];
            let steps = &steps[..taken];
            // Every step, or the ones picked; each column in one loop, and a column the block
            // holds as it is recorded in one copy when every step is.
            use crate::results::vehicle::electric_column as col;
            macro_rules! record {
                ($($column:ident: |$j:ident| $value:expr;)*) => {
                    if picked == taken {
                        $(hist.at_mut(col::$column).extend((0..taken).map(|$j| $value));)*
                    } else {
                        $(hist.at_mut(col::$column).extend(pick.iter().map(|&$j| $value));)*
                    }
                };
            }
            macro_rules! copy {
                ($($column:ident: $from:expr;)*) => {
                    if picked == taken {
                        $(hist.at_mut(col::$column).extend_from_slice(&$from[from..from + taken]);)*
                    } else {
                        $(hist.at_mut(col::$column).extend(pick.iter().map(|&j| $from[from + j]));)*
                    }
                };
            }
            record! {
                TIME: |j| steps[j].t;
                TARGET_SPEED: |j| steps[j].v * 3.6;
                SPEED: |j| steps[j].v * 3.6;
                SHORTFALL: |_j| 0.0;
                GRADE: |j| steps[j].grade * 100.0;
                MOTOR_SPEED: |j| c.motor_speed[from + j] * 30.0 / std::f64::consts::PI;
                QUADRANT: |j| f64::from(quadrant(c.motor_speed[from + j], c.torque[from + j]));
                FRICTION: |j| -c.friction[from + j];
            }
            copy! {
                FORCE: c.force;
                WHEEL: c.wheel;
                MOTOR_TORQUE: c.torque;
                MOTOR_EFFICIENCY: c.eta;
                MOTOR_POWER: c.electrical;
                INVERTER_POWER: c.dc;
                BATTERY_POWER: out.power_w;
                BATTERY_CURRENT: p.current_a;
                BATTERY_VOLTAGE: out.terminal_v;
                SOC: p.soc_end;
            }
        }

        // Where limits bind often, blocks end early and most of their first pass goes to waste:
        // after a block that ended early the next takes at most twice as many steps as it did.
        cache.block.block_steps = if taken < m || bound {
            (2 * taken).clamp(SHORT_BLOCK, BLOCK)
        } else {
            BLOCK
        };
        t.steps += taken;
        st.pack = state;
        core.totals = t;
        let stretched = battery.stretched.min(taken);
        core.paths.stretch += stretched;
        core.paths.block += taken - stretched;
        if taken > 0 {
            core.v = steps[taken - 1].v;
            st.current_prev = 0.0;
        }
        Ok((taken, taken < m || bound))
    }
}

//! The next step's source voltage, worked out from this step's square root: a shorter battery
//! recurrence.
//!
//! A step's SOC waits on the last step's current, and the current on the source voltage `E`
//! through the square root of its quadratic. Looked up afresh, the next step's `E` waits on the
//! current, the SOC, the OCV look-up and the RC voltages as well:
//! `E' = OCV(SOC − I·h/Q) − Σ φ·(I·R + (v − I·R)·e^{−h/τ})`. Where the SOC stays on one straight
//! piece of the OCV table (slope `m`), that is, exactly,
//!
//! `E' = q − G·I`, with `q = OCV(SOC) − Σ φ·e^{−h/τ}·v` and `G = m·h/Q + Σ φ·R·(1 − e^{−h/τ})`,
//!
//! and with `I = (E − √D)/(2R)`, `E' = (q − g·E) + g·√D`, `g = G/(2R)`: `q` and `g·E` wait only on
//! this step's start, so `E'` is two operations after the square root. (For the other form of
//! the current, `2P/(E + √D)`, it is the same number; `E − √D` cancels there, but `g·(E − √D)`
//! is ~10⁻⁴ of `E'`, so the cancellation costs nothing in `E'`.) Where the step's discriminant
//! is negative (the current held at the maximum-power point, `E/(2R)`), `√D` counts as 0.
//!
//! [`Pack::advance`] works it out; [`Pack::circuit_of`] takes it where it was worked out for the
//! state's SOC and the step length, and looks `E` up afresh otherwise (the first step, a new
//! step length, a step that crossed a breakpoint of the OCV). Every path of a run (the step
//! path and the block path) does the same, so they agree to the bit; `E'`
//! differs from the fresh look-up in its last bits only.

use super::{carried_source_voltage, Circuit, Pack, StepConstants};

/// The next step's source voltage (V), with the SOC and the step length (s) it holds for, and
/// the straight piece of the OCV that SOC lies on, which the next step's carry takes up in turn
/// while the SOC stays on it. [`Carry::NONE`] (NaN throughout) holds for nothing. Plain numbers,
/// no `Option`, so that a loop keeps them in registers.
#[derive(Debug, Clone, Copy)]
pub struct Carry {
    pub(crate) e: f64,
    pub(crate) soc: f64,
    pub(crate) h: f64,
    pub(crate) piece: Piece,
}

/// A straight piece of the OCV, `[x₀, x₁)` in SOC, and its `G = slope·h/Q + Σ φ·R·(1 − e^{−h/τ})`
/// over one step length, Ω. [`Piece::NONE`] (NaN throughout) contains no SOC.
#[derive(Debug, Clone, Copy)]
pub struct Piece {
    pub(crate) x0: f64,
    pub(crate) x1: f64,
    pub(crate) g: f64,
}

impl Piece {
    /// No piece.
    pub const NONE: Piece = Piece {
        x0: f64::NAN,
        x1: f64::NAN,
        g: f64::NAN,
    };

    /// Whether `soc` lies on the piece.
    #[inline(always)]
    pub(crate) fn holds(&self, soc: f64) -> bool {
        self.x0 <= soc && soc < self.x1
    }
}

impl Carry {
    /// No carry.
    pub const NONE: Carry = Carry {
        e: f64::NAN,
        soc: f64::NAN,
        h: f64::NAN,
        piece: Piece::NONE,
    };

    /// Whether the carry holds for a step from `soc` of the length of `k`.
    #[inline(always)]
    pub(crate) fn holds(&self, soc: f64, k: &StepConstants) -> bool {
        self.soc == soc && self.h == k.h
    }
}

/// Two carries are equal when every number is, bit for bit (so [`Carry::NONE`] is itself).
impl PartialEq for Carry {
    fn eq(&self, o: &Self) -> bool {
        let bits =
            |c: &Carry| [c.e, c.soc, c.h, c.piece.x0, c.piece.x1, c.piece.g].map(f64::to_bits);
        bits(self) == bits(o)
    }
}

impl Pack {
    /// The piece of the OCV that `soc` lies on, with `hint` as the OCV's look-up at `soc` left
    /// it, for step constants `k`.
    #[inline(always)]
    pub(crate) fn piece(&self, soc: f64, hint: usize, k: &StepConstants) -> Piece {
        match self.ocv.piece(soc, hint) {
            Some((x0, x1, slope)) => Piece {
                x0,
                x1,
                g: k.piece_g(slope),
            },
            None => Piece::NONE,
        }
    }

    /// The next step's carry: from this step's circuit `c`, its `q` (see the module's notes),
    /// the square root of its discriminant (`root`, 0 where it is negative), the piece of the
    /// OCV the step started on and the SOC at its end. [`Carry::NONE`] where the SOC left the
    /// piece.
    #[inline(always)]
    pub(crate) fn carry(
        k: &StepConstants,
        c: &Circuit,
        q: f64,
        root: f64,
        piece: Piece,
        soc_end: f64,
    ) -> Carry {
        if !piece.holds(soc_end) {
            return Carry::NONE;
        }
        Carry {
            e: carried_source_voltage(q, piece.g, 0.5 / c.r, c.e, root),
            soc: soc_end,
            h: k.h,
            piece,
        }
    }
}

//! The thermal run's nodes, the pack, the cabin and the coolant loop, stepped exactly over a
//! thermal step (or the FTP-75's parked soak), each seeing the others' temperatures at the
//! step's start, with the books of every heat flow that the summary's closure checks.

use crate::results::ledger::J_PER_WH;
use crate::thermal::model::NodeStep;
use crate::thermal::ThermalModel;
use crate::thermal::{CoolantSummary, ThermalSummary};

/// What heats the nodes over a step, and how the cabin is linked to ambient.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Sources {
    /// The circuit's losses over the step, J: the pack's heat.
    pub pack_j: f64,
    /// The pack's heater (positive) or chiller (negative), W.
    pub conditioning_w: f64,
    /// The drive's losses into the coolant over the step, J.
    pub drive_j: f64,
    /// The HVAC's heat into the cabin, W.
    pub hvac_w: f64,
    /// The cabin's conductance to ambient (its shell, with the fresh air while the key is on),
    /// W/K.
    pub cabin_ua: f64,
}

/// The nodes' temperatures, °C, and their heat books, J, since the soak they started from.
#[derive(Debug, Clone)]
pub(super) struct Nodes {
    pub t_pack: f64,
    pub t_cab: f64,
    pub t_cool: f64,
    soak: f64,
    generated: f64,
    conditioned: f64,
    pack_from_coolant: f64,
    pack_to_amb: f64,
    pack_to_cab: f64,
    hvac_heat: f64,
    other: f64,
    cab_to_amb: f64,
    drive_heat: f64,
    cool_to_amb: f64,
    cool_to_pack: f64,
}

impl Nodes {
    /// Every node at the soak temperature `soak`, °C, and empty books.
    pub fn soaked(soak: f64) -> Self {
        Self {
            t_pack: soak,
            t_cab: soak,
            t_cool: soak,
            soak,
            generated: 0.0,
            conditioned: 0.0,
            pack_from_coolant: 0.0,
            pack_to_amb: 0.0,
            pack_to_cab: 0.0,
            hvac_heat: 0.0,
            other: 0.0,
            cab_to_amb: 0.0,
            drive_heat: 0.0,
            cool_to_amb: 0.0,
            cool_to_pack: 0.0,
        }
    }

    /// The nodes over `dt` seconds at ambient `t_amb`, heated by `src` (and the cabin by its
    /// occupants' and sun's `cabin_other_heat_w`).
    pub fn step(&mut self, th: &ThermalModel, t_amb: f64, src: &Sources, dt: f64) {
        let (pack, cabin) = (&th.pack, &th.cabin);
        let g_pc = pack.conductance_to_cabin_w_per_k;
        let g_pk = th.coolant.map_or(0.0, |c| c.conductance_to_pack_w_per_k);
        let per_s = |j: f64| if dt > 0.0 { j / dt } else { 0.0 };
        let (t_pack, t_cab, t_cool) = (self.t_pack, self.t_cab, self.t_cool);
        let p = pack.step(
            t_pack,
            per_s(src.pack_j),
            src.conditioning_w,
            t_amb,
            t_cab,
            (g_pk, t_cool),
            dt,
        );
        self.pack_from_coolant += p.link_heat_j(g_pk, t_cool, dt);
        if let Some(coolant) = th.coolant {
            let q = per_s(src.drive_j);
            let c = coolant.step(t_cool, q, t_amb, t_pack, dt);
            self.drive_heat += q * dt;
            self.cool_to_amb -= c.link_heat_j(coolant.radiator_w_per_k, t_amb, dt);
            self.cool_to_pack -= c.link_heat_j(g_pk, t_pack, dt);
            self.t_cool = c.end_c;
        }
        self.conditioned += src.conditioning_w * dt;
        let links = [(src.cabin_ua, t_amb), (g_pc, t_pack)];
        let q_cab = src.hvac_w + th.cabin_other_heat_w;
        let c = NodeStep::exact(t_cab, cabin.heat_capacity_j_per_k, q_cab, &links, dt);
        self.generated += src.pack_j;
        self.pack_to_amb -= p.link_heat_j(pack.conductance_to_ambient_w_per_k, t_amb, dt);
        self.pack_to_cab -= p.link_heat_j(g_pc, t_cab, dt);
        self.hvac_heat += src.hvac_w * dt;
        self.other += th.cabin_other_heat_w * dt;
        self.cab_to_amb -= c.link_heat_j(src.cabin_ua, t_amb, dt);
        // The cabin's share of the pack's link, from the cabin's side.
        self.other += c.link_heat_j(g_pc, t_pack, dt);
        (self.t_pack, self.t_cab) = (p.end_c, c.end_c);
    }

    /// The books into `s` (the pack's and the cabin's heat, the coolant's, their closure).
    pub fn summarise(&self, th: &ThermalModel, s: &mut ThermalSummary) {
        let (pack, cabin, soak) = (&th.pack, &th.cabin, self.soak);
        s.pack_end_c = self.t_pack;
        s.cabin_end_c = self.t_cab;
        s.resistance_factor_end = pack.resistance_factor(self.t_pack);
        s.pack_heat_generated_wh = self.generated / J_PER_WH;
        s.pack_heat_to_ambient_wh = self.pack_to_amb / J_PER_WH;
        s.pack_heat_to_cabin_wh = self.pack_to_cab / J_PER_WH;
        s.pack_heat_stored_wh = pack.heat_capacity_j_per_k * (self.t_pack - soak) / J_PER_WH;
        s.cabin_hvac_heat_wh = self.hvac_heat / J_PER_WH;
        s.cabin_heat_to_ambient_wh = self.cab_to_amb / J_PER_WH;
        s.pack_conditioning_heat_wh = self.conditioned / J_PER_WH;
        let pack_book = closure(
            pack.heat_capacity_j_per_k * (self.t_pack - soak),
            self.generated + self.conditioned + self.pack_from_coolant
                - self.pack_to_amb
                - self.pack_to_cab,
        );
        let coolant_book = th.coolant.map_or(0.0, |c| {
            closure(
                c.heat_capacity_j_per_k * (self.t_cool - soak),
                self.drive_heat - self.cool_to_amb - self.cool_to_pack,
            )
        });
        s.coolant = th.coolant.map(|_| CoolantSummary {
            start_c: soak,
            end_c: self.t_cool,
            drive_heat_wh: self.drive_heat / J_PER_WH,
            to_ambient_wh: self.cool_to_amb / J_PER_WH,
            to_pack_wh: self.cool_to_pack / J_PER_WH,
        });
        let cabin_book = closure(
            cabin.heat_capacity_j_per_k * (self.t_cab - soak),
            self.hvac_heat + self.other - self.cab_to_amb,
        );
        s.heat_closure_relative_error = pack_book.max(cabin_book).max(coolant_book);
    }
}

/// `|a − b|` relative to the larger magnitude (0 where both are 0).
fn closure(a: f64, b: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    if scale > 0.0 {
        (a - b).abs() / scale
    } else {
        0.0
    }
}

//! The steady-state monitor of a steady solve over the stepped roof: the drag on the building,
//! the minimum u/U0 over the lower roof, the leading-edge reattachment and the step vortex, each
//! steady to 0.5 % over the last 10 % of iterations (`STEADY_RULE`).

/// The steady rule, as written into the outputs: the two integral quantities and the
/// two that tell whether the recirculation zones on the lower roof have stopped moving.
pub const STEADY_RULE: &str = "drag on the building, min u/U0, leading-edge reattachment x/H and step-vortex min u/U0 on z = 1.05 H over the lower roof each within 0.5 % over the last 10 % of iterations, at every one of the last 20 % of iterations (from iteration 100)";

/// What the steady monitor reads from one iterate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MonitorSample {
    /// Streamwise force on the building [N/m].
    pub drag_n_per_m: f64,
    /// Min u/U0 on the line z = 1.05 H over the lower roof.
    pub min_u: f64,
    /// x/H where the leading-edge bubble reattaches on that line (None: no bubble, or it does
    /// not reattach on the roof).
    pub reattachment_xh: Option<f64>,
    /// Step-vortex strength: min u/U0 on the line over the last 0.5 H before the step wall.
    pub vortex_min_u: f64,
}

/// The monitored figures of a line u/U0(x/H) over the lower roof (x/H = 0..step).
pub fn line_sample(xh: &[f64], ur: &[f64], step_xh: f64, drag_n_per_m: f64) -> MonitorSample {
    let rec = crate::profile::recirculation::zones_on(xh, ur, step_xh, 0.05);
    let reattachment_xh = rec
        .leading_edge_bubble
        .filter(|z| z.end_x_over_h < step_xh)
        .map(|z| z.end_x_over_h);
    let vortex_min_u = xh
        .iter()
        .zip(ur)
        .filter(|(x, _)| **x >= step_xh - 0.5)
        .map(|(_, u)| *u)
        .fold(f64::INFINITY, f64::min);
    MonitorSample {
        drag_n_per_m,
        min_u: ur.iter().copied().fold(f64::INFINITY, f64::min),
        reattachment_xh,
        vortex_min_u,
    }
}

/// The steady-state criterion: drag and min u/U0 over the lower roof (the two), the
/// leading-edge reattachment x/H and the step-vortex strength, each within `tol` (0.5 %) over
/// the last `window` (10 %) of the iterations, and that at every one of the last `hold` (20 %)
/// of the iterations (so a figure passing through a turning point is not taken as settled). The zone figures are there because drag
/// and min u/U0 settle while the bubble is still growing (Case 1 mesh, realizable: steady by
/// drag and min u at iteration 1939 with reattachment at x/H 0.341; 0.362 at the residual
/// tolerance, 1187 iterations later). A residual rule cannot be the criterion: OpenFOAM's
/// pressure residual stalls near 1e-4 on this case, so it would never stop.
#[derive(Clone, Debug)]
pub struct SteadyMonitor {
    pub tol: f64,
    pub window: f64,
    /// The spreads must have passed at every one of the last `hold` (20 %) of the iterations.
    pub hold: f64,
    /// No verdict before this many iterations (the window must hold enough of them).
    pub min_iterations: usize,
    /// |min u/U0| (and the vortex min) below this is measured against it (a value near zero
    /// has no relative scale).
    pub u_floor: f64,
    /// Reattachment x/H below this is measured against it (a bubble shorter than OpenFOAM's
    /// probe spacing of 0.05 H has no useful relative scale).
    pub reattachment_floor: f64,
    pub drag: Vec<f64>,
    pub min_u: Vec<f64>,
    /// NaN where the bubble does not reattach on the roof (or there is none).
    pub reattachment_xh: Vec<f64>,
    pub vortex_min_u: Vec<f64>,
    /// Wall time [s] since the start at each iteration.
    pub elapsed_s: Vec<f64>,
    /// First iteration of the current unbroken run of iterations at which all spreads passed.
    pub steady_since: Option<usize>,
    pub converged_at: Option<usize>,
}

impl Default for SteadyMonitor {
    fn default() -> Self {
        SteadyMonitor {
            tol: 0.005,
            window: 0.10,
            hold: 0.20,
            min_iterations: 100,
            u_floor: 0.01,
            reattachment_floor: 0.05,
            drag: Vec::new(),
            min_u: Vec::new(),
            reattachment_xh: Vec::new(),
            vortex_min_u: Vec::new(),
            elapsed_s: Vec::new(),
            steady_since: None,
            converged_at: None,
        }
    }
}

/// Iterations in the last `frac` of `n`: ceil(frac n), at least 1.
pub fn window_len(n: usize, frac: f64) -> usize {
    ((frac * n as f64).ceil() as usize).clamp(1, n.max(1))
}

/// Spread (max - min) over the last `frac` of `v`, relative to max(|last|, floor). NaN marks
/// "absent" (e.g. no reattachment): a window of only NaN has spread 0 (steadily absent), a
/// window mixing NaN and values has spread infinity (the figure appears or vanishes).
pub fn window_spread(v: &[f64], frac: f64, floor: f64) -> f64 {
    let n = v.len();
    if n == 0 {
        return f64::INFINITY;
    }
    let w = window_len(n, frac);
    let tail = &v[n - w..];
    let nan = tail.iter().filter(|x| x.is_nan()).count();
    if nan == w {
        return 0.0;
    }
    if nan > 0 {
        return f64::INFINITY;
    }
    let (lo, hi) = tail
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    (hi - lo) / v[n - 1].abs().max(floor)
}

impl SteadyMonitor {
    /// Record one iteration; true when the criterion holds (first time: `converged_at`).
    pub fn push(&mut self, s: MonitorSample, elapsed_s: f64) -> bool {
        self.drag.push(s.drag_n_per_m);
        self.min_u.push(s.min_u);
        self.reattachment_xh
            .push(s.reattachment_xh.unwrap_or(f64::NAN));
        self.vortex_min_u.push(s.vortex_min_u);
        self.elapsed_s.push(elapsed_s);
        let n = self.drag.len();
        if self.steady_now() {
            self.steady_since.get_or_insert(n);
        } else {
            self.steady_since = None;
        }
        // The spreads must have held at every iteration of the last `hold` of the iterations,
        // not only now: at a turning point of a figure its window spread is small for a while
        // (Case 1 mesh, realizable: the bubble shrank to x/H 0.339 at iteration 1680, where
        // the spreads passed from 1684 with drag settled, then grew to 0.362 by 3118; a hold
        // of one window, 10 %, still passed at 1870, two windows do not).
        let ok = self
            .steady_since
            .is_some_and(|since| n - since + 1 >= window_len(n, self.hold));
        if ok && self.converged_at.is_none() {
            self.converged_at = Some(n);
        }
        ok
    }
    /// The criterion on the series recorded so far.
    pub fn steady_now(&self) -> bool {
        self.drag.len() >= self.min_iterations
            && self.spreads().iter().all(|&(_, sp)| sp <= self.tol)
    }
    /// (quantity, relative spread over the window) of the four monitored series.
    pub fn spreads(&self) -> [(&'static str, f64); 4] {
        let w = self.window;
        [
            ("drag", window_spread(&self.drag, w, 1e-30)),
            ("min u/U0", window_spread(&self.min_u, w, self.u_floor)),
            (
                "reattachment x/H",
                window_spread(&self.reattachment_xh, w, self.reattachment_floor),
            ),
            (
                "step-vortex min u/U0",
                window_spread(&self.vortex_min_u, w, self.u_floor),
            ),
        ]
    }
    pub fn seconds_to_converge(&self) -> Option<f64> {
        self.converged_at.map(|n| self.elapsed_s[n - 1])
    }
}

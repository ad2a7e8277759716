//! A low-rank approximation `T = Σ_k u_k v_kᵀ` of the stiff part of a system's
//! Jacobian, and the solve with `W = I − hγ T` that a linearly implicit
//! (Rosenbrock-W) step needs at every stage.
//!
//! The stiff couplings of a rotor drop are scalar forces — a contact's normal
//! force, its friction force — each depending steeply on one combination of the
//! states (penetration and its rate, the slip velocity, eq. 27). Each is a
//! rank-one term: `u_k` says what one newton does to the state rates, `v_k` is
//! the force's gradient. With r terms, the Sherman–Morrison–Woodbury identity
//! `W⁻¹ = I + hγ U (I_r − hγ VᵀU)⁻¹ Vᵀ` costs an r×r factorisation per step and
//! O(n r) per stage, instead of an n×n factorisation.

use nalgebra::DMatrix;

use crate::model::component::SlipSaturation;
use crate::model::dense_rows::dot4;

/// Rank-one terms `u_k v_kᵀ`. Each column is a sparse part (state index,
/// value) plus a combination of *shared* dense columns: a ball contact touches
/// six states; a shaft contact reaches the rotor's modal coordinates only
/// through the two rows of Φ at its node, which every term at that node shares.
/// The shared columns are registered once, with their Gram matrix, so the
/// per-step work grows with the number of terms, not with their length.
#[derive(Debug, Clone, Default)]
pub struct LowRankJacobian {
    n: usize,
    entries_u: Vec<(usize, f64)>,
    entries_v: Vec<(usize, f64)>,
    /// Coefficients of the shared columns in each term: (shared index, value).
    shared_u: Vec<(usize, f64)>,
    shared_v: Vec<(usize, f64)>,
    /// Where each term's entries start in the four lists above (one past the last term at the end).
    start_u: Vec<usize>,
    start_v: Vec<usize>,
    start_su: Vec<usize>,
    start_sv: Vec<usize>,
    /// Shared dense columns, each kept as its nonzero span (first index, values),
    /// and their Gram matrix `s_gᵀ s_h`.
    shared: Vec<(usize, Vec<f64>)>,
    gram: DMatrix<f64>,
    /// Which shared columns are nonzero at each state, by state (CSR:
    /// `cover[cover_start[i]..cover_start[i + 1]]` holds (column, value) at state i).
    cover_start: Vec<usize>,
    cover: Vec<(usize, f64)>,
    /// Whether the Gram matrix and the cover lag the shared columns.
    shared_stale: bool,
    /// Whether some term's gradient uses shared column g (only those are dotted in `project`).
    v_shared_used: Vec<bool>,
    scratch: Vec<f64>,
    /// Buffers of [`LowRankJacobian::coupling_into`]: its products, and the
    /// shared columns some gradient uses with their place among them.
    coupling_work: Vec<f64>,
    coupling_used: Vec<usize>,
    coupling_position: Vec<usize>,
    shared_dots: Vec<f64>,
    shared_coefs: Vec<f64>,
    /// Each term's saturating law, if it has one (a friction force; see
    /// [`SlipSaturation`]): the term is then `u φ(vᵀΔy)` rather than `u vᵀΔy`.
    saturation: Vec<Option<SlipSaturation>>,
}

impl LowRankJacobian {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            start_u: vec![0],
            start_v: vec![0],
            start_su: vec![0],
            start_sv: vec![0],
            scratch: vec![0.0; n],
            ..Default::default()
        }
    }

    /// Number of shared columns registered.
    pub fn n_shared(&self) -> usize {
        self.shared.len()
    }

    /// Registers a shared dense column (kept across [`LowRankJacobian::clear`]); returns its index.
    pub fn add_shared(&mut self, column: Vec<f64>) -> usize {
        assert_eq!(column.len(), self.n, "a shared column has the state's length");
        let first = column.iter().position(|&v| v != 0.0).unwrap_or(0);
        let last = column.iter().rposition(|&v| v != 0.0).map_or(first, |l| l + 1);
        self.shared.push((first, column[first..last].to_vec()));
        let g = self.shared.len();
        self.shared_dots.resize(g, 0.0);
        self.shared_coefs.resize(g, 0.0);
        self.v_shared_used.resize(g, false);
        self.shared_stale = true;
        g - 1
    }

    /// The Gram matrix and the cover of the shared columns as registered, built
    /// once after the last [`LowRankJacobian::add_shared`]: `G_gh = Σ_i s_g[i] s_h[i]`
    /// over the states both touch (a rotor's modal rows and a support's mass
    /// columns touch few states in common).
    fn refresh_shared(&mut self) {
        if !self.shared_stale {
            return;
        }
        let (n, g) = (self.n, self.shared.len());
        let mut count = vec![0usize; n + 1];
        for (start, values) in &self.shared {
            for (i, v) in values.iter().enumerate() {
                if *v != 0.0 {
                    count[start + i + 1] += 1;
                }
            }
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let mut cover = vec![(0usize, 0.0f64); count[n]];
        let mut fill = count.clone();
        for (h, (start, values)) in self.shared.iter().enumerate() {
            for (i, &v) in values.iter().enumerate() {
                if v != 0.0 {
                    cover[fill[start + i]] = (h, v);
                    fill[start + i] += 1;
                }
            }
        }
        let mut gram = DMatrix::zeros(g, g);
        for i in 0..n {
            let at = &cover[count[i]..count[i + 1]];
            for &(a, x) in at {
                for &(b, y) in at {
                    gram[(a, b)] += x * y;
                }
            }
        }
        (self.cover_start, self.cover, self.gram) = (count, cover, gram);
        self.shared_stale = false;
    }

    /// The shared columns nonzero at state i, with their values there.
    #[inline]
    fn covering(&self, i: usize) -> &[(usize, f64)] {
        &self.cover[self.cover_start[i]..self.cover_start[i + 1]]
    }

    /// Adds `x` times shared column `g` to the effect column of the term being built.
    #[inline]
    pub fn add_u_shared(&mut self, g: usize, x: f64) {
        if x != 0.0 {
            self.shared_u.push((g, x));
        }
    }

    /// Adds `x` times shared column `g` to the gradient of the term being built.
    #[inline]
    pub fn add_v_shared(&mut self, g: usize, x: f64) {
        if x != 0.0 {
            self.shared_v.push((g, x));
            self.v_shared_used[g] = true;
        }
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Number of rank-one terms.
    pub fn rank(&self) -> usize {
        self.start_u.len() - 1
    }

    /// Whether term k carries a saturating law.
    pub fn is_saturating(&self, k: usize) -> bool {
        matches!(self.saturation.get(k), Some(Some(_)))
    }

    /// Whether any term saturates.
    pub fn saturates(&self) -> bool {
        self.saturation.iter().any(Option::is_some)
    }

    /// How finely term k's response can be computed, N: a saturating term's
    /// φ is a difference of two friction forces, so it carries their rounding.
    pub fn response_rounding(&self, k: usize) -> f64 {
        match self.saturation.get(k).copied().flatten() {
            Some(law) => 2e-14 * law.normal_force().abs() * law.peak_coefficient(),
            None => 0.0,
        }
    }

    /// Whether term k's response stays near its tangent
    /// ([`SlipSaturation::nearly_linear`]) between coordinates `offset` and
    /// `offset + x`: always for a linear term.
    pub fn nearly_linear(&self, k: usize, offset: f64, x: f64) -> bool {
        self.saturation.get(k).copied().flatten().is_none_or(|law| law.nearly_linear(offset) && law.nearly_linear(x))
    }

    /// Term k's response measured from coordinate `offset` (where the step
    /// starts, when T was built steps before): φ(offset + x) − φ(offset) and
    /// φ'(offset + x); x and 1 for a linear term.
    pub fn response_from(&self, k: usize, offset: f64, x: f64) -> (f64, f64) {
        match self.saturation.get(k).copied().flatten() {
            Some(law) if offset != 0.0 => {
                let (a, d) = law.increment(offset + x);
                (a - law.increment(offset).0, d)
            }
            Some(law) => law.increment(x),
            None => (x, 1.0),
        }
    }

    /// Term k's saturating law, if it has one.
    pub fn law(&self, k: usize) -> Option<SlipSaturation> {
        self.saturation.get(k).copied().flatten()
    }

    /// Term k's response φ(x) and φ'(x) at its coordinate x = v_kᵀΔy: x and 1
    /// for a linear term.
    pub fn response(&self, k: usize, x: f64) -> (f64, f64) {
        self.response_from(k, 0.0, x)
    }

    pub fn clear(&mut self) {
        self.entries_u.clear();
        self.entries_v.clear();
        self.shared_u.clear();
        self.shared_v.clear();
        self.start_u.truncate(1);
        self.start_v.truncate(1);
        self.start_su.truncate(1);
        self.start_sv.truncate(1);
        self.saturation.clear();
        self.v_shared_used.fill(false);
    }

    /// Appends the term `u vᵀ` from its nonzero entries (repeated indices add up).
    pub fn push_sparse(&mut self, u: impl IntoIterator<Item = (usize, f64)>, v: impl IntoIterator<Item = (usize, f64)>) {
        let n = self.n;
        self.entries_u.extend(u.into_iter().filter(|&(i, x)| x != 0.0 && i < n));
        self.entries_v.extend(v.into_iter().filter(|&(i, x)| x != 0.0 && i < n));
        self.end_term();
    }

    /// Adds entry `i` of the term being built (after the last [`LowRankJacobian::end_term`]).
    #[inline]
    pub fn add_u(&mut self, i: usize, x: f64) {
        if x != 0.0 {
            self.entries_u.push((i, x));
        }
    }

    /// Adds entry `i` of the gradient of the term being built.
    #[inline]
    pub fn add_v(&mut self, i: usize, x: f64) {
        if x != 0.0 {
            self.entries_v.push((i, x));
        }
    }

    /// Closes the term built by [`LowRankJacobian::add_u`] and [`LowRankJacobian::add_v`].
    pub fn end_term(&mut self) {
        self.end_saturating_term(None);
    }

    /// Closes the term being built, with its saturating law.
    pub fn end_saturating_term(&mut self, law: Option<SlipSaturation>) {
        self.saturation.push(law);
        self.start_u.push(self.entries_u.len());
        self.start_v.push(self.entries_v.len());
        self.start_su.push(self.shared_u.len());
        self.start_sv.push(self.shared_v.len());
    }

    /// Re-linearises saturating term k at coordinate `x` from its law's point
    /// (the slip moved by x/σ, N kept): its gradient σ∇s is rescaled to the
    /// slope there and the law moved with it. Returns the factor the gradient,
    /// and so row k of the coupling VᵀU, was scaled by (1 where the term has
    /// no law or the slope there is not positive).
    pub fn relinearise(&mut self, k: usize, x: f64) -> f64 {
        let Some(law) = self.law(k) else { return 1.0 };
        let moved = law.relinearised(x);
        let factor = moved.slope() / law.slope();
        if !(factor.is_finite() && factor > 0.0) {
            return 1.0;
        }
        for e in &mut self.entries_v[self.start_v[k]..self.start_v[k + 1]] {
            e.1 *= factor;
        }
        for e in &mut self.shared_v[self.start_sv[k]..self.start_sv[k + 1]] {
            e.1 *= factor;
        }
        self.saturation[k] = Some(moved);
        factor
    }

    /// Appends the term `u vᵀ` from dense columns.
    pub fn push_dense(&mut self, u: &[f64], v: &[f64]) {
        self.push_sparse(u.iter().copied().enumerate(), v.iter().copied().enumerate());
    }

    fn u_col(&self, k: usize) -> &[(usize, f64)] {
        &self.entries_u[self.start_u[k]..self.start_u[k + 1]]
    }
    fn v_col(&self, k: usize) -> &[(usize, f64)] {
        &self.entries_v[self.start_v[k]..self.start_v[k + 1]]
    }
    /// The span of states any shared column touches.
    fn shared_span(&self) -> (usize, usize) {
        let lo = self.shared.iter().map(|(s, _)| *s).min().unwrap_or(0);
        let hi = self.shared.iter().map(|(s, v)| s + v.len()).max().unwrap_or(0);
        (lo, hi)
    }

    fn u_shared(&self, k: usize) -> &[(usize, f64)] {
        &self.shared_u[self.start_su[k]..self.start_su[k + 1]]
    }
    fn v_shared(&self, k: usize) -> &[(usize, f64)] {
        &self.shared_v[self.start_sv[k]..self.start_sv[k + 1]]
    }

    /// `out[k] = v_k · x`: the state seen by each term.
    pub fn project(&mut self, x: &[f64], out: &mut [f64]) {
        let mut dots = std::mem::take(&mut self.shared_dots);
        for ((d, (start, s)), _) in dots.iter_mut().zip(&self.shared).zip(&self.v_shared_used).filter(|(_, used)| **used) {
            *d = dot4(s, &x[*start..*start + s.len()]);
        }
        for (k, o) in out.iter_mut().enumerate().take(self.rank()) {
            *o = self.v_col(k).iter().map(|&(i, v)| v * x[i]).sum::<f64>()
                + self.v_shared(k).iter().map(|&(g, a)| a * dots[g]).sum::<f64>();
        }
        self.shared_dots = dots;
    }

    /// `out += Σ_k c_k u_k`.
    pub fn expand_add(&mut self, c: &[f64], out: &mut [f64]) {
        let mut coefs = std::mem::take(&mut self.shared_coefs);
        coefs.fill(0.0);
        for (k, &ck) in c.iter().enumerate().take(self.rank()) {
            if ck != 0.0 {
                for &(i, u) in self.u_col(k) {
                    out[i] += ck * u;
                }
                for &(g, b) in self.u_shared(k) {
                    coefs[g] += ck * b;
                }
            }
        }
        for ((start, s), &a) in self.shared.iter().zip(&coefs) {
            if a != 0.0 {
                for (o, v) in out[*start..].iter_mut().zip(s) {
                    *o += a * v;
                }
            }
        }
        self.shared_coefs = coefs;
    }

    /// `out += T x`.
    pub fn apply_add(&mut self, x: &[f64], out: &mut [f64]) {
        let mut c = vec![0.0; self.rank()];
        self.project(x, &mut c);
        self.expand_add(&c, out);
    }

    /// The r×r coupling `VᵀU` of the terms with one another.
    pub fn coupling(&mut self) -> DMatrix<f64> {
        let mut c = DMatrix::zeros(0, 0);
        self.coupling_into(&mut c);
        c
    }

    /// [`LowRankJacobian::coupling`] into `c`, reusing its storage. With each
    /// column split into its sparse part and its shared part (coefficients
    /// α over the shared columns s_g for v, β for u),
    /// `v_a·u_b = v̂_a·û_b + (v̂_a·s)·β_b + α_a·(s·û_b + G β_b)`, G the Gram
    /// matrix: the sparse parts met through a scattered copy of each û_b, the
    /// sparse parts' dots with the shared columns through the columns that
    /// cover each entry (a support node's velocity meets its own support's
    /// mass columns, not the rotor's), and the rest over each term's few
    /// shared coefficients.
    pub fn coupling_into(&mut self, c: &mut DMatrix<f64>) {
        self.refresh_shared();
        let (r, g) = (self.rank(), self.shared.len());
        fit_square(c, r);
        let (lo, hi) = self.shared_span();
        let outside = |col: &[(usize, f64)]| col.iter().all(|(i, _)| !(lo..hi).contains(i));
        if (0..r).all(|k| outside(self.v_col(k)) && outside(self.u_col(k))) {
            self.coupling_apart_into(c);
            return;
        }
        // s·û_b + G β_b is needed only at the shared columns some gradient
        // uses (a drop's: the rotor's rows, not a support's mass columns).
        let (mut used, mut position) = (std::mem::take(&mut self.coupling_used), std::mem::take(&mut self.coupling_position));
        used.clear();
        position.clear();
        position.resize(g, usize::MAX);
        for (h, _) in self.v_shared_used.iter().enumerate().filter(|(_, u)| **u) {
            position[h] = used.len();
            used.push(h);
        }
        let nu = used.len();
        let mut work = std::mem::take(&mut self.coupling_work);
        work.clear();
        work.resize(r * g + r * nu, 0.0);
        // Per term: v̂_a·s over the g columns, s·û_b + G β_b over the used ones.
        let (v_dots, u_dots) = work.split_at_mut(r * g);
        for k in 0..r {
            for &(i, v) in self.v_col(k) {
                for &(h, s) in self.covering(i) {
                    v_dots[k * g + h] += v * s;
                }
            }
            for &(i, u) in self.u_col(k) {
                for &(h, s) in self.covering(i) {
                    if position[h] != usize::MAX {
                        u_dots[k * nu + position[h]] += u * s;
                    }
                }
            }
            for &(h, b) in self.u_shared(k) {
                for (d, gv) in u_dots[k * nu..(k + 1) * nu].iter_mut().zip(&used) {
                    *d += self.gram[(*gv, h)] * b;
                }
            }
        }
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.resize(self.n, 0.0);
        for b in 0..r {
            for &(i, u) in self.u_col(b) {
                scratch[i] += u;
            }
            let u_dots_b = &u_dots[b * nu..(b + 1) * nu];
            for a in 0..r {
                let sparse: f64 = self.v_col(a).iter().map(|&(i, v)| v * scratch[i]).sum();
                let v_dots_a = &v_dots[a * g..(a + 1) * g];
                let via_u: f64 = self.u_shared(b).iter().map(|&(h, beta)| v_dots_a[h] * beta).sum();
                let via_v: f64 = self.v_shared(a).iter().map(|&(h, alpha)| alpha * u_dots_b[position[h]]).sum();
                c[(a, b)] = sparse + via_u + via_v;
            }
            for &(i, _) in self.u_col(b) {
                scratch[i] = 0.0;
            }
        }
        self.scratch = scratch;
        self.coupling_work = work;
        (self.coupling_used, self.coupling_position) = (used, position);
    }

    /// [`LowRankJacobian::coupling_into`] where no term's sparse part meets a
    /// shared column (a drop's terms: their sparse parts are the spin and the
    /// bearing's own states, the shared columns the rotor's modal rows):
    /// `v_a·u_b = v̂_a·û_b + α_aᵀ G β_b` over the few shared coefficients each
    /// term has, without the length-g products.
    fn coupling_apart_into(&mut self, c: &mut DMatrix<f64>) {
        let (r, g) = (self.rank(), self.shared.len());
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.resize(self.n, 0.0);
        // Both column-major.
        let gram = self.gram.as_slice();
        let out = c.as_mut_slice();
        for b in 0..r {
            for &(i, u) in self.u_col(b) {
                scratch[i] += u;
            }
            for a in 0..r {
                let sparse: f64 = self.v_col(a).iter().map(|&(i, v)| v * scratch[i]).sum();
                let mut shared = 0.0;
                for &(h, alpha) in self.v_shared(a) {
                    for &(hb, beta) in self.u_shared(b) {
                        shared += alpha * gram[h + hb * g] * beta;
                    }
                }
                out[a + b * r] = sparse + shared;
            }
            for &(i, _) in self.u_col(b) {
                scratch[i] = 0.0;
            }
        }
        self.scratch = scratch;
    }

    /// Factorises `W = I − hγ T` for the step at hand.
    pub fn shifted(&mut self, h_gamma: f64) -> ShiftedSolve<'_> {
        let coupling = self.coupling();
        ShiftedSolve { jac: self, h_gamma, small: SmallShift::new(&coupling, h_gamma) }
    }
}

/// Gives `m` the shape n×n, keeping its storage where it has it already
/// (nalgebra's `resize_mut` reallocates on every call, ~280 instructions,
/// which the small solves here paid hundreds of thousands of times a drop);
/// the caller writes every entry.
pub fn fit_square(m: &mut DMatrix<f64>, n: usize) {
    if m.shape() != (n, n) {
        m.resize_mut(n, n, 0.0);
    }
}

/// The r×r matrix `S = I_r − hγ VᵀU` of the Woodbury identity, factorised.
///
/// r is a handful (two to four terms per contact) and S is factorised once per
/// step, so the LU with partial pivoting is done in place in flat buffers that
/// live as long as the integration: nalgebra's dynamic LU spent more on
/// allocation and bookkeeping than on arithmetic at this size (callgrind:
/// ~6k instructions per step for r = 8).
#[derive(Debug, Clone, Default)]
pub struct SmallShift {
    r: usize,
    /// L (unit, below the diagonal) and U, row-major.
    lu: Vec<f64>,
    /// Row exchanges: row i was swapped with `pivots[i]`.
    pivots: Vec<usize>,
    singular: bool,
}

impl SmallShift {
    /// Factorises `I − hγ C` for the coupling `C = VᵀU`.
    pub fn new(coupling: &DMatrix<f64>, h_gamma: f64) -> Self {
        let mut s = Self::default();
        s.refactor(coupling, h_gamma);
        s
    }

    /// Factorises `I − hγ C` again, reusing the buffers.
    pub fn refactor(&mut self, coupling: &DMatrix<f64>, h_gamma: f64) {
        let r = coupling.nrows();
        self.r = r;
        self.singular = false;
        self.lu.clear();
        for i in 0..r {
            self.lu.extend((0..r).map(|j| f64::from(u8::from(i == j)) - h_gamma * coupling[(i, j)]));
        }
        self.pivots.clear();
        let a = &mut self.lu;
        for k in 0..r {
            // The largest |entry| of column k at or below the diagonal (the last of equals).
            let mut p = k;
            for x in k + 1..r {
                if a[x * r + k].abs().total_cmp(&a[p * r + k].abs()) != std::cmp::Ordering::Less {
                    p = x;
                }
            }
            self.pivots.push(p);
            if p != k {
                let (top, bottom) = a.split_at_mut(p * r);
                top[k * r..(k + 1) * r].swap_with_slice(&mut bottom[..r]);
            }
            let pivot = a[k * r + k];
            if pivot == 0.0 || !pivot.is_finite() {
                self.singular = true;
                return;
            }
            let (upper, lower) = a.split_at_mut((k + 1) * r);
            let row_k = &upper[k * r + k + 1..(k + 1) * r];
            for row_i in lower.chunks_exact_mut(r) {
                let l = row_i[k] / pivot;
                row_i[k] = l;
                if l != 0.0 {
                    for (x, y) in row_i[k + 1..].iter_mut().zip(row_k) {
                        *x -= l * y;
                    }
                }
            }
        }
    }

    /// Whether S is singular (hγ hit the inverse of an eigenvalue of T): shorten the step.
    pub fn is_singular(&self) -> bool {
        self.singular
    }

    /// Overwrites `z` with `S⁻¹ z`. Returns false if S is singular.
    pub fn solve_in_place(&mut self, z: &mut [f64]) -> bool {
        let r = self.r;
        if self.singular {
            return false;
        }
        let a = &self.lu;
        for (k, &p) in self.pivots.iter().enumerate() {
            z.swap(k, p);
        }
        for i in 1..r {
            let s: f64 = (0..i).map(|j| a[i * r + j] * z[j]).sum();
            z[i] -= s;
        }
        for i in (0..r).rev() {
            let s: f64 = (i + 1..r).map(|j| a[i * r + j] * z[j]).sum();
            z[i] = (z[i] - s) / a[i * r + i];
        }
        true
    }
}

/// `W⁻¹ = (I − hγ T)⁻¹ = I + hγ U S⁻¹ Vᵀ` applied to full state vectors.
pub struct ShiftedSolve<'a> {
    jac: &'a mut LowRankJacobian,
    h_gamma: f64,
    small: SmallShift,
}

impl ShiftedSolve<'_> {
    pub fn is_singular(&self) -> bool {
        self.small.is_singular()
    }

    /// Overwrites `x` with `W⁻¹ x`. Returns false if `W` is singular.
    pub fn solve_in_place(&mut self, x: &mut [f64]) -> bool {
        let mut z = vec![0.0; self.jac.rank()];
        self.jac.project(x, &mut z);
        if !self.small.solve_in_place(&mut z) {
            return false;
        }
        z.iter_mut().for_each(|v| *v *= self.h_gamma);
        self.jac.expand_add(&z, x);
        true
    }
}


#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// The in-place LU against nalgebra's, on a shift whose first pivot is zero
    /// (row exchanges needed) and on a singular one.
    #[test]
    fn small_shift_solves_with_row_exchanges_and_flags_a_singular_shift() {
        // I − 1·C with C chosen so that S = [[0, 2, 1], [1, 1, 0], [3, 0, 5]].
        let s = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 5.0]);
        let c = DMatrix::<f64>::identity(3, 3) - &s;
        let mut small = SmallShift::new(&c, 1.0);
        assert!(!small.is_singular());
        let b = [1.0, -2.0, 0.5];
        let mut z = b;
        assert!(small.solve_in_place(&mut z));
        let expect = s.lu().solve(&DVector::from_column_slice(&b)).unwrap();
        for i in 0..3 {
            assert!((z[i] - expect[i]).abs() < 1e-12, "{i}: {} vs {}", z[i], expect[i]);
        }
        // S = I − C with C = I: singular.
        let mut singular = SmallShift::new(&DMatrix::identity(2, 2), 1.0);
        assert!(singular.is_singular());
        assert!(!singular.solve_in_place(&mut [1.0, 1.0]));
    }

    /// Terms whose sparse parts lie apart from the shared columns (a drop's:
    /// the shared columns on the rotor's modal states, the sparse parts on the
    /// spin and a bearing's own states) take `coupling_apart_into`; VᵀU must
    /// equal the dense product. Leaving out the Gram term, or a term's
    /// repeated shared coefficient, fails it.
    #[test]
    fn the_coupling_of_terms_apart_from_the_shared_columns_is_the_dense_product() {
        let n = 8;
        let mut jac = LowRankJacobian::new(n);
        let col = |shift: f64| -> Vec<f64> { (0..n).map(|i| if i < 4 { (i as f64 + shift).sin() } else { 0.0 }).collect() };
        let shared = [col(0.3), col(1.7), col(-0.9)];
        for s in &shared {
            jac.add_shared(s.clone());
        }
        let (mut us, mut vs) = (Vec::new(), Vec::new());
        for k in 0..3 {
            let kf = k as f64;
            let (mut u, mut v) = (DVector::<f64>::zeros(n), DVector::<f64>::zeros(n));
            for (g, a, b) in [(k % 3, 0.6 + kf, -0.4 * kf), ((k + 1) % 3, -1.1, 0.8), (k % 3, 0.25, 0.0)] {
                jac.add_u_shared(g, a);
                jac.add_v_shared((g + 1) % 3, b + 0.3);
                u += DVector::from_column_slice(&shared[g]) * a;
                v += DVector::from_column_slice(&shared[(g + 1) % 3]) * (b + 0.3);
            }
            for (i, x, y) in [(4 + k, 1.5, -0.7), (7, -0.3 * kf, 2.0)] {
                jac.add_u(i, x);
                jac.add_v(i, y);
                u[i] += x;
                v[i] += y;
            }
            jac.end_term();
            us.push(u);
            vs.push(v);
        }
        let mut c = DMatrix::zeros(0, 0);
        jac.coupling_into(&mut c);
        for a in 0..3 {
            for b in 0..3 {
                let expect = vs[a].dot(&us[b]);
                assert!((c[(a, b)] - expect).abs() < 1e-12, "C[{a},{b}] {} vs {expect}", c[(a, b)]);
            }
        }
    }

    #[test]
    fn woodbury_solve_matches_the_dense_inverse() {
        let n = 7;
        let mut jac = LowRankJacobian::new(n);
        let h_gamma = 0.37;
        let mut dense = DMatrix::<f64>::identity(n, n);
        for k in 0..3 {
            let u: Vec<f64> = (0..n).map(|i| ((i * 7 + k * 3) % 5) as f64 - 2.0).collect();
            let v: Vec<f64> = (0..n).map(|i| ((i * 3 + k * 5) % 4) as f64 * 0.7 - 1.0).collect();
            jac.push_dense(&u, &v);
            dense -= h_gamma * DVector::from_column_slice(&u) * DVector::from_column_slice(&v).transpose();
        }
        // A sparse term with a repeated index: (2, 1.0) + (2, 0.5) is 1.5.
        jac.push_sparse([(2, 1.0), (5, -2.0), (2, 0.5)], [(1, 0.25), (6, 3.0)]);
        let (mut u, mut v) = (DVector::zeros(n), DVector::zeros(n));
        (u[2], u[5], v[1], v[6]) = (1.5, -2.0, 0.25, 3.0);
        dense -= h_gamma * u * v.transpose();
        // Terms made partly of shared columns.
        let s0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.9).cos()).collect();
        let s1: Vec<f64> = (0..n).map(|i| if i < 3 { 0.0 } else { (i as f64).sqrt() }).collect();
        let (g0, g1) = (jac.add_shared(s0.clone()), jac.add_shared(s1.clone()));
        for (a, b) in [(0.7, -1.3), (2.0, 0.4)] {
            jac.add_u_shared(g0, a);
            jac.add_u(4, 0.5);
            jac.add_v_shared(g1, b);
            jac.add_v_shared(g0, 0.3);
            jac.add_v(0, -1.0);
            jac.end_term();
            let mut u = DVector::from_column_slice(&s0) * a;
            u[4] += 0.5;
            let mut v = DVector::from_column_slice(&s1) * b + DVector::from_column_slice(&s0) * 0.3;
            v[0] -= 1.0;
            dense -= h_gamma * u * v.transpose();
        }
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 0.5).collect();
        let mut x = b.clone();
        assert!(jac.shifted(h_gamma).solve_in_place(&mut x));
        let back = &dense * DVector::from_column_slice(&x);
        for i in 0..n {
            assert!((back[i] - b[i]).abs() < 1e-12, "row {i}: {} vs {}", back[i], b[i]);
        }
        // T x by terms equals the dense product.
        let mut tx = vec![0.0; n];
        jac.apply_add(&b, &mut tx);
        let dense_t = (DMatrix::<f64>::identity(n, n) - dense) / h_gamma;
        let expect = dense_t * DVector::from_column_slice(&b);
        for i in 0..n {
            assert!((tx[i] - expect[i]).abs() < 1e-12);
        }
    }
}

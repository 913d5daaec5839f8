//! Square-free decomposition and square-free bases.
//!
//! Yun's algorithm (Yun 1976; von zur Gathen & Gerhard, *Modern Computer Algebra*, Alg. 14.21)
//! over Z: every gcd is primitive and every division exact, so no fraction appears. In
//! characteristic 0 the factors are the products of the irreducible factors of each
//! multiplicity. The rational versions clear denominators and return monic factors.
//!
//! A square-free basis of several polynomials ([`square_free_basis`]) is a list of pairwise
//! coprime square-free polynomials whose product has the same roots as the product of the
//! inputs: the "coprime base" of root isolation and of projection.

use crate::budget::{Budget, BudgetExceeded};

use super::{MPoly, UPoly, Var, ZPoly};

impl ZPoly {
    /// Yun's square-free decomposition over Z.
    ///
    /// Given `self`. Returns `[(f_1, m_1), ...]` with each `f_i` primitive, positive leading
    /// coefficient, square-free and non-constant, pairwise coprime, multiplicities strictly
    /// increasing, such that `prod f_i^m_i` equals `self` up to a constant factor (the content
    /// and sign). Empty for constants and for zero.
    ///
    /// ```
    /// use qeplan::poly::ZPoly;
    /// // 2 (x - 1) (x + 1)^2 = 2x^3 + 2x^2 - 2x - 2
    /// let d = ZPoly::from_i64s(&[-2, -2, 2, 2]).square_free_decomposition();
    /// assert_eq!(d, vec![(ZPoly::from_i64s(&[-1, 1]), 1), (ZPoly::from_i64s(&[1, 1]), 2)]);
    /// ```
    pub fn square_free_decomposition(&self) -> Vec<(ZPoly, u32)> {
        self.square_free_decomposition_budgeted(&Budget::unlimited()).expect("unlimited budget")
    }
    /// [`ZPoly::square_free_decomposition`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn square_free_decomposition_budgeted(&self, budget: &Budget) -> Result<Vec<(ZPoly, u32)>, BudgetExceeded> {
        let f = self.primitive_budgeted("polynomial gcd", budget)?;
        if f.degree().unwrap_or(0) == 0 {
            return Ok(Vec::new());
        }
        let df = f.derivative();
        // Step 1: a_0 = gcd(f, f'), b_1 = f / a_0, d_1 = f' / a_0 - b_1'.
        let a0 = f.gcd_budgeted(&df, budget)?;
        if a0.degree() == Some(0) {
            return Ok(vec![(f, 1)]);
        }
        charge_div(&f, &a0, budget)?;
        charge_div(&df, &a0, budget)?;
        let mut b = f.div_exact(&a0).expect("invariant: the gcd divides");
        let mut d = sub(&df.div_exact(&a0).expect("invariant: the gcd divides"), &b.derivative());
        let mut out = Vec::new();
        let mut i = 1u32;
        // Step 2: a_i = gcd(b_i, d_i) collects the factors of multiplicity exactly i.
        loop {
            let a = b.gcd_budgeted(&d, budget)?;
            if a.degree().unwrap_or(0) > 0 {
                out.push((a.clone(), i));
            }
            charge_div(&b, &a, budget)?;
            b = b.div_exact(&a).expect("invariant: the gcd divides");
            if b.degree().unwrap_or(0) == 0 {
                break;
            }
            charge_div(&d, &a, budget)?;
            let c = d.div_exact(&a).expect("invariant: the gcd divides");
            d = sub(&c, &b.derivative());
            i += 1;
        }
        Ok(out)
    }
    /// The square-free part: the product of the factors of [`ZPoly::square_free_decomposition`],
    /// i.e. `self / gcd(self, self')` made primitive with positive leading coefficient.
    /// `1` for non-zero constants, `0` for zero.
    pub fn square_free_part(&self) -> ZPoly {
        self.square_free_part_budgeted(&Budget::unlimited()).expect("unlimited budget")
    }
    /// [`ZPoly::square_free_part`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn square_free_part_budgeted(&self, budget: &Budget) -> Result<ZPoly, BudgetExceeded> {
        if self.is_zero() {
            return Ok(ZPoly::zero());
        }
        let f = self.primitive_budgeted("polynomial gcd", budget)?;
        if f.degree() == Some(0) {
            return Ok(f);
        }
        let g = f.gcd_budgeted(&f.derivative(), budget)?;
        charge_div(&f, &g, budget)?;
        f.div_exact(&g).expect("invariant: the gcd divides").primitive_budgeted("polynomial gcd", budget)
    }
}

/// Charge the exact division `a / d` by its schoolbook cost: `(deg a - deg d + 1) * deg d`
/// coefficient products of the operands' sizes (the quotient's coefficients are no larger).
fn charge_div(a: &ZPoly, d: &ZPoly, budget: &Budget) -> Result<(), BudgetExceeded> {
    let (n, m) = (a.coeffs().len() as u64, d.coeffs().len() as u64);
    let (ba, bd) = (a.max_bits() as u64, d.max_bits() as u64);
    budget.charge_words("polynomial gcd", crate::budget::cost::poly_mul(n.saturating_sub(m) + 1, ba, m, bd.max(ba)))
}

fn sub(a: &ZPoly, b: &ZPoly) -> ZPoly {
    let n = a.coeffs().len().max(b.coeffs().len());
    let z = crate::arith::Int::zero();
    ZPoly::new(
        (0..n)
            .map(|k| a.coeffs().get(k).unwrap_or(&z) - b.coeffs().get(k).unwrap_or(&z))
            .collect(),
    )
}

impl UPoly {
    /// Yun's square-free decomposition over Q.
    ///
    /// Given `self`. Returns `[(f_1, m_1), ...]` with each `f_i` monic, square-free and
    /// non-constant, pairwise coprime, multiplicities strictly increasing, and
    /// `lc(self) * prod f_i^m_i = self`. Empty for constants and for zero.
    ///
    /// ```
    /// use qeplan::poly::UPoly;
    /// // x^3 (x - 1): x has multiplicity 3, x - 1 multiplicity 1
    /// let d = UPoly::from_i64s(&[0, 0, 0, -1, 1]).square_free_decomposition();
    /// assert_eq!(d, vec![(UPoly::from_i64s(&[-1, 1]), 1), (UPoly::from_i64s(&[0, 1]), 3)]);
    /// ```
    pub fn square_free_decomposition(&self) -> Vec<(UPoly, u32)> {
        self.square_free_decomposition_budgeted(&Budget::unlimited()).expect("unlimited budget")
    }
    /// [`UPoly::square_free_decomposition`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn square_free_decomposition_budgeted(&self, budget: &Budget) -> Result<Vec<(UPoly, u32)>, BudgetExceeded> {
        let (_, z) = self.to_primitive_z_budgeted("polynomial gcd", budget)?;
        Ok(z
            .square_free_decomposition_budgeted(budget)?
            .into_iter()
            .map(|(f, m)| (UPoly::from(&f).monic(), m))
            .collect())
    }
    /// The monic square-free part `self / gcd(self, self')`; `1` for non-zero constants, `0` for
    /// zero.
    pub fn square_free_part(&self) -> UPoly {
        self.square_free_part_budgeted(&Budget::unlimited()).expect("unlimited budget")
    }
    /// [`UPoly::square_free_part`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn square_free_part_budgeted(&self, budget: &Budget) -> Result<UPoly, BudgetExceeded> {
        let (_, z) = self.to_primitive_z_budgeted("polynomial gcd", budget)?;
        Ok(UPoly::from(&z.square_free_part_budgeted(budget)?).monic())
    }
}

/// A square-free basis of `ps`.
///
/// Given polynomials `ps` (zero polynomials and constants are ignored). Returns monic,
/// square-free, non-constant, pairwise coprime polynomials whose product has exactly the real
/// and complex roots of the product of the non-zero inputs. Deterministic: the order follows
/// the inputs.
///
/// ```
/// use qeplan::poly::{UPoly, sqfree::square_free_basis};
/// // (x^2 - 1) and (x - 1)^2 (x - 2) share x - 1
/// let b = square_free_basis(&[UPoly::from_i64s(&[-1, 0, 1]), UPoly::from_i64s(&[-2, 5, -4, 1])]);
/// assert_eq!(b, vec![UPoly::from_i64s(&[-1, 1]), UPoly::from_i64s(&[1, 1]), UPoly::from_i64s(&[-2, 1])]);
/// ```
pub fn square_free_basis(ps: &[UPoly]) -> Vec<UPoly> {
    square_free_basis_budgeted(ps, &Budget::unlimited()).expect("unlimited budget")
}

/// [`square_free_basis`] under a budget.
///
/// # Errors
/// [`BudgetExceeded`] in stage `"polynomial gcd"`.
pub fn square_free_basis_budgeted(ps: &[UPoly], budget: &Budget) -> Result<Vec<UPoly>, BudgetExceeded> {
    let mut basis: Vec<ZPoly> = Vec::new();
    for p in ps {
        let (_, z) = p.to_primitive_z_budgeted("polynomial gcd", budget)?;
        if z.degree().unwrap_or(0) == 0 {
            continue;
        }
        let mut f = z.square_free_part_budgeted(budget)?;
        // Refine: split every basis element against f; what is left of f is new.
        let mut next = Vec::with_capacity(basis.len() + 2);
        for b in basis {
            if f.degree().unwrap_or(0) == 0 {
                next.push(b);
                continue;
            }
            let g = b.gcd_budgeted(&f, budget)?;
            if g.degree().unwrap_or(0) == 0 {
                next.push(b);
                continue;
            }
            charge_div(&b, &g, budget)?;
            charge_div(&f, &g, budget)?;
            let rest = b.div_exact(&g).expect("invariant: the gcd divides");
            f = f.div_exact(&g).expect("invariant: the gcd divides");
            next.push(g);
            if rest.degree().unwrap_or(0) > 0 {
                next.push(rest);
            }
        }
        if f.degree().unwrap_or(0) > 0 {
            next.push(f);
        }
        basis = next;
    }
    Ok(basis.iter().map(|z| UPoly::from(z).monic()).collect())
}

const STAGE: &str = "polynomial gcd";

/// Whether `prim`, primitive in `v`, is square-free, certified by an image: the other
/// variables set to integers where the degree in `v` is kept. If `prim = q^2 r` with `q` of
/// positive degree in `v` (a repeated factor free of `v` would divide the content, which is 1),
/// every image keeping the degree is `q(a)^2 r(a)` with `q(a)` still of positive degree, so an
/// image without a repeated root proves `prim` square-free. `false` means "not shown" (the
/// caller computes the gcd), never "not square-free".
fn square_free_by_image(prim: &MPoly, v: Var, budget: &Budget) -> Result<bool, BudgetExceeded> {
    let d = prim.degree_in(v);
    if d <= 1 {
        // Primitive of degree 1: its only factor of positive degree is itself, once.
        return Ok(true);
    }
    let others: Vec<Var> = prim.vars().into_iter().filter(|&w| w != v).collect();
    for attempt in 0..2i64 {
        let pts: Vec<(Var, crate::arith::Rat)> = others.iter().enumerate().map(|(i, &w)| (w, crate::arith::Rat::from_i64(3 + 7 * i as i64 + 13 * attempt))).collect();
        let at: Vec<(Var, &crate::arith::Rat)> = pts.iter().map(|(w, a)| (*w, a)).collect();
        let q = prim.subst_rats_budgeted(&at, STAGE, budget)?;
        let Some(u) = q.to_upoly_budgeted(v, STAGE, budget)? else { continue };
        if u.degree() != Some(d as usize) {
            continue;
        }
        let g = u.gcd_budgeted(&u.derivative(), budget)?;
        if g.degree() == Some(0) {
            return Ok(true);
        }
    }
    Ok(false)
}

impl MPoly {
    /// The square-free part `p / gcd(p, dp/dx_1, ..., dp/dx_k)` over all variables, in canonical
    /// associate form: the product of the distinct irreducible factors. `1` for non-zero
    /// constants, `0` for zero.
    ///
    /// ```
    /// use qeplan::poly::{MPoly, Var};
    /// let (x, y) = (MPoly::var(Var::new("x")), MPoly::var(Var::new("y")));
    /// let p = &(&x - &y).pow(2) * &x; // x (x - y)^2
    /// assert_eq!(p.square_free_part(), &(&x * &x) - &(&x * &y));
    /// ```
    pub fn square_free_part(&self) -> MPoly {
        self.square_free_part_budgeted(&Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::square_free_part`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn square_free_part_budgeted(&self, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        if self.is_zero() {
            return Ok(MPoly::zero());
        }
        if self.as_constant().is_some() {
            return Ok(MPoly::one());
        }
        // Split off the content in one variable v: repeated factors free of v live in the
        // content (recursion on fewer variables); those involving v divide the primitive part
        // and, in characteristic 0, its derivative in v one time fewer.
        let v = *self
            .vars()
            .iter()
            .min_by_key(|&&v| self.degree_in(v))
            .expect("a non-constant polynomial has a variable");
        let content = self.content_in_budgeted(v, budget)?;
        let prim = self.exact_div(&content).expect("invariant: the content divides");
        let sq_prim = prim.square_free_part_of_primitive_budgeted(v, budget)?;
        let sq_content = content.square_free_part_budgeted(budget)?;
        Ok(sq_content.mul_budgeted(&sq_prim, budget)?.canonical_associate())
    }
    /// The square-free part of a polynomial primitive in `v` (its content in `v` is a
    /// constant; not checked): `p / gcd(p, dp/dv)`, in canonical associate form, with the gcd
    /// skipped when an image proves `p` square-free already.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn square_free_part_of_primitive_budgeted(&self, v: Var, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        if self.as_constant().is_some() {
            return Ok(if self.is_zero() { MPoly::zero() } else { MPoly::one() });
        }
        if square_free_by_image(self, v, budget)? {
            return Ok(self.canonical_associate());
        }
        let g = self.gcd_budgeted(&self.derivative(v), budget)?;
        Ok(self.exact_div(&g).expect("invariant: the gcd divides").canonical_associate())
    }
}

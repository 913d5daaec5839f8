//! Printing polynomials in the qeplan grammar (round-trips through the parser).
//!
//! Terms go highest degree first; a coefficient is written `3/4*x^2`, `-x`, `2*x*y^3`.

use crate::arith::Rat;

/// Append one term `coef * mono` to `out`, the monomial written by `mono` (`has_mono` false for
/// the constant term), with signs and unit coefficients handled, and no monomial or coefficient
/// string built on the way.
pub(crate) fn push_term_with(out: &mut String, coef: &Rat, has_mono: bool, mono: impl FnOnce(&mut String)) {
    let neg = coef.is_negative();
    if out.is_empty() {
        if neg {
            out.push('-');
        }
    } else {
        out.push_str(if neg { " - " } else { " + " });
    }
    if !has_mono || !coef.abs_is_one() {
        coef.write_abs(out).expect("writing to a String cannot fail");
        if has_mono {
            out.push('*');
        }
    }
    if has_mono {
        mono(out);
    }
}

/// Append `x` or `x^3` to `out`.
pub(crate) fn push_power(out: &mut String, v: &str, k: u32) {
    out.push_str(v);
    if k != 1 {
        out.push('^');
        push_u32(out, k);
    }
}

/// Append the decimal digits of `k` (without the formatting machinery: exponents are printed
/// for every term of every polynomial shown or compared by its text).
pub(crate) fn push_u32(out: &mut String, mut k: u32) {
    let mut buf = [0u8; 10];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (k % 10) as u8;
        k /= 10;
        if k == 0 {
            break;
        }
    }
    out.push_str(std::str::from_utf8(&buf[i..]).expect("ASCII digits"));
}

/// Format a dense univariate coefficient list (lowest first) in variable `v`.
pub fn format_univariate(c: &[Rat], v: &str) -> String {
    let mut out = String::new();
    for (k, a) in c.iter().enumerate().rev() {
        if a.is_zero() {
            continue;
        }
        push_term_with(&mut out, a, k > 0, |out| push_power(out, v, k as u32));
    }
    if out.is_empty() {
        out.push('0');
    }
    out
}

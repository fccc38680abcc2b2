//! The two loops every product is made of, each with a fixed accumulation order.
//!
//! Call them inside [`crate::Kernel::run`]; they are `#[inline(always)]` so that the kernel
//! path's instructions apply to them.

/// The lanes of [`dot`]: eight partial sums, one AVX2 register.
pub const LANES: usize = 8;

/// `Σ_i a_i·b_i` over eight lanes: lane `l` accumulates the elements `i ≡ l (mod 8)` of the
/// leading multiple of eight with fused multiply-adds, the tail accumulates the rest in order,
/// and the lanes are summed as `((l0 + l4) + (l1 + l5)) + ((l2 + l6) + (l3 + l7))`, then the tail
/// is added. Panics if the lengths differ.
#[inline(always)]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len(), "dot of slices of different lengths");
    let mut acc = [0.0f32; LANES];
    let (a8, a_tail) = a.as_chunks::<LANES>();
    let (b8, b_tail) = b.as_chunks::<LANES>();
    for (x, y) in a8.iter().zip(b8) {
        for l in 0..LANES {
            acc[l] = x[l].mul_add(y[l], acc[l]);
        }
    }
    let mut tail = 0.0f32;
    for (x, y) in a_tail.iter().zip(b_tail) {
        tail = x.mul_add(*y, tail);
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// `y_i ← α·x_i + y_i` with one fused multiply-add per element. Panics if the lengths differ.
#[inline(always)]
pub fn axpy(alpha: f32, x: &[f32], y: &mut [f32]) {
    assert_eq!(x.len(), y.len(), "axpy of slices of different lengths");
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi = alpha.mul_add(*xi, *yi);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot_sums_in_its_documented_order() {
        let a: Vec<f32> = (0..19).map(|i| 1.0 + i as f32 * 0.37).collect();
        let b: Vec<f32> = (0..19).map(|i| 0.5 - i as f32 * 0.11).collect();
        let mut lanes = [0.0f32; 8];
        for i in 0..16 {
            lanes[i % 8] = a[i].mul_add(b[i], lanes[i % 8]);
        }
        let mut tail = 0.0f32;
        for i in 16..19 {
            tail = a[i].mul_add(b[i], tail);
        }
        let want =
            ((lanes[0] + lanes[4]) + (lanes[1] + lanes[5])) + ((lanes[2] + lanes[6]) + (lanes[3] + lanes[7])) + tail;
        assert_eq!(dot(&a, &b).to_bits(), want.to_bits());
        let exact: f64 = a.iter().zip(&b).map(|(x, y)| f64::from(*x) * f64::from(*y)).sum();
        assert!((f64::from(dot(&a, &b)) - exact).abs() < 1e-5 * exact.abs());
    }

    #[test]
    fn axpy_is_one_rounding_per_element() {
        let mut y = vec![1.0f32, -2.0, 3.0];
        axpy(0.1, &[1.0, 2.0, 3.0], &mut y);
        assert_eq!(y, vec![0.1f32.mul_add(1.0, 1.0), 0.1f32.mul_add(2.0, -2.0), 0.1f32.mul_add(3.0, 3.0)]);
    }
}

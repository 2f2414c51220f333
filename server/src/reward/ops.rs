//! Fused CPU custom ops (forward and backward) for the transformer's elementwise layers:
//! layer normalisation, GELU and the linear layers' bias.
//!
//! Why: composed from candle ops, a layer norm is five full-size passes forward and about
//! fifteen backward, and candle's GELU backward is a chain of ten; on a paper-sized batch each
//! pass is a 50–100 MB tensor that is allocated, page-faulted and freed. Each op here is one
//! pass forward and one backward (parallel over rows), with the same math: LayerNorm as in
//! `torch.nn.LayerNorm` (biased variance, eps inside the root), GELU with the tanh
//! approximation (candle's `gelu`). Tested against the composed versions, gradients included.
//!
//! The ops have CPU kernels only: [`layer_norm`] and [`gelu`] run them on CPU tensors and the
//! composed versions ([`composed_layer_norm`], [`composed_gelu`]) on any other device, so a
//! CUDA build trains the same model. The device check is the only per-call cost.

use candle_core::{CpuStorage, CustomOp1, CustomOp2, CustomOp3, D, Layout, Shape, Storage, Tensor};
use rayon::prelude::*;

use super::simd::simd_kernel;

pub(super) fn err(msg: &str) -> candle_core::Error {
    candle_core::Error::Msg(msg.into())
}

pub(super) fn slice<'a>(s: &'a CpuStorage, l: &Layout) -> candle_core::Result<&'a [f32]> {
    let CpuStorage::F32(v) = s else {
        return Err(err("fused ops expect f32"));
    };
    let (a, b) = l
        .contiguous_offsets()
        .ok_or_else(|| err("fused ops expect contiguous inputs"))?;
    Ok(&v[a..b])
}

pub(super) fn data(t: &Tensor) -> candle_core::Result<Vec<f32>> {
    let t = t.contiguous()?;
    let (st, l) = t.storage_and_layout();
    match &*st {
        Storage::Cpu(s) => Ok(slice(s, l)?.to_vec()),
        _ => Err(err("fused ops run on the CPU")),
    }
}

/// Rows per parallel task.
const ROWS: usize = 64;

/// Layer normalisation over the last dimension with learned scale and shift.
#[derive(Clone, Copy, Debug)]
pub struct LayerNormOp {
    pub eps: f32,
}

/// One row: (mean, 1/std). Inlined into the dispatched kernels below. The sums run in 16
/// independent lanes: one running sum is a chain the compiler may not reorder, which kept
/// these loops scalar.
#[inline(always)]
fn row_stats(x: &[f32], eps: f32) -> (f32, f32) {
    const LANES: usize = 16;
    let n = x.len() as f32;
    let (chunks, tail) = x.as_chunks::<LANES>();
    let mut acc = [0f32; LANES];
    for c in chunks {
        for i in 0..LANES {
            acc[i] += c[i];
        }
    }
    let mean = (acc.iter().sum::<f32>() + tail.iter().sum::<f32>()) / n;
    let mut acc = [0f32; LANES];
    for c in chunks {
        for i in 0..LANES {
            acc[i] += (c[i] - mean) * (c[i] - mean);
        }
    }
    let var =
        (acc.iter().sum::<f32>() + tail.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>()) / n;
    (mean, 1.0 / (var + eps).sqrt())
}

simd_kernel! {
    pub(super) fn ln_row(x: &[f32], w: &[f32], b: &[f32], eps: f32, y: &mut [f32]) {
        let (mean, rstd) = row_stats(x, eps);
        for (((yv, &xv), &wv), &bv) in y.iter_mut().zip(x).zip(w).zip(b) {
            *yv = (xv - mean) * rstd * wv + bv;
        }
    }
}

simd_kernel! {
    /// One row's backward: dx into `dx`, dw and db accumulated.
    fn ln_row_grad(x: &[f32], w: &[f32], dy: &[f32], eps: f32, dx: &mut [f32], dw: &mut [f32], db: &mut [f32]) {
        let (mean, rstd) = row_stats(x, eps);
        let n = x.len() as f32;
        let (mut s1, mut s2) = (0f32, 0f32);
        for i in 0..x.len() {
            let xhat = (x[i] - mean) * rstd;
            let g = dy[i] * w[i];
            s1 += g;
            s2 += g * xhat;
            dw[i] += dy[i] * xhat;
            db[i] += dy[i];
        }
        let (m1, m2) = (s1 / n, s2 / n);
        for i in 0..x.len() {
            let xhat = (x[i] - mean) * rstd;
            dx[i] = rstd * (dy[i] * w[i] - m1 - xhat * m2);
        }
    }
}

impl CustomOp3 for LayerNormOp {
    fn name(&self) -> &'static str {
        "fused-layer-norm"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
        s3: &CpuStorage,
        l3: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let (x, w, b) = (slice(s1, l1)?, slice(s2, l2)?, slice(s3, l3)?);
        let d = w.len();
        if d == 0 || b.len() != d || x.len() % d != 0 {
            return Err(err("layer norm: shapes do not match"));
        }
        let mut y = vec![0f32; x.len()];
        y.par_chunks_mut(ROWS * d)
            .zip(x.par_chunks(ROWS * d))
            .for_each(|(yc, xc)| {
                for (yr, xr) in yc.chunks_exact_mut(d).zip(xc.chunks_exact(d)) {
                    ln_row(xr, w, b, self.eps, yr);
                }
            });
        Ok((CpuStorage::F32(y), l1.shape().clone()))
    }

    fn bwd(
        &self,
        x: &Tensor,
        w: &Tensor,
        b: &Tensor,
        _res: &Tensor,
        grad: &Tensor,
    ) -> candle_core::Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
        let (xv, wv, dy) = (data(x)?, data(w)?, data(grad)?);
        let d = wv.len();
        let mut dx = vec![0f32; xv.len()];
        let (dw, db) = dx
            .par_chunks_mut(ROWS * d)
            .zip(xv.par_chunks(ROWS * d).zip(dy.par_chunks(ROWS * d)))
            .fold(
                || (vec![0f32; d], vec![0f32; d]),
                |(mut dw, mut db), (dxc, (xc, dyc))| {
                    for ((dxr, xr), dyr) in dxc
                        .chunks_exact_mut(d)
                        .zip(xc.chunks_exact(d))
                        .zip(dyc.chunks_exact(d))
                    {
                        ln_row_grad(xr, &wv, dyr, self.eps, dxr, &mut dw, &mut db);
                    }
                    (dw, db)
                },
            )
            .reduce(
                || (vec![0f32; d], vec![0f32; d]),
                |(mut a, mut b), (c, e)| {
                    a.iter_mut().zip(&c).for_each(|(x, y)| *x += y);
                    b.iter_mut().zip(&e).for_each(|(x, y)| *x += y);
                    (a, b)
                },
            );
        Ok((
            Some(Tensor::from_vec(dx, x.shape(), x.device())?),
            Some(Tensor::from_vec(dw, w.shape(), w.device())?),
            Some(Tensor::from_vec(db, b.shape(), b.device())?),
        ))
    }
}

/// `x` normalised over its last dimension, scaled by `w` and shifted by `b`: one fused op on
/// the CPU, [`composed_layer_norm`] on other devices.
pub fn layer_norm(x: &Tensor, w: &Tensor, b: &Tensor, eps: f32) -> candle_core::Result<Tensor> {
    if !x.device().is_cpu() {
        return composed_layer_norm(x, w, b, eps);
    }
    x.contiguous()?
        .apply_op3(&w.contiguous()?, &b.contiguous()?, LayerNormOp { eps })
}

/// The same layer norm from differentiable candle ops (candle-nn's own has no backward).
pub fn composed_layer_norm(
    x: &Tensor,
    w: &Tensor,
    b: &Tensor,
    eps: f32,
) -> candle_core::Result<Tensor> {
    let mean = x.mean_keepdim(D::Minus1)?;
    let xc = x.broadcast_sub(&mean)?;
    let var = xc.sqr()?.mean_keepdim(D::Minus1)?;
    xc.broadcast_div(&(var + eps as f64)?.sqrt()?)?
        .broadcast_mul(w)?
        .broadcast_add(b)
}

/// A bias added to every row of `x` (`[..., N]` + `[N]`).
///
/// Why: candle's `broadcast_add` backward sums the gradient over the leading dimensions with a
/// strided reduction (for each of the N outputs, a walk down the column), a tenth of a
/// transformer epoch on the MiniGrid shape; here the bias gradient is row sums accumulated per
/// thread in cache order, and the input's gradient is the incoming one, not a copy.
#[derive(Clone, Copy, Debug)]
pub struct BiasAddOp;

/// Rows per parallel task of the bias gradient.
const BIAS_ROWS: usize = 256;

simd_kernel! {
    fn add_rows(x: &[f32], b: &[f32], y: &mut [f32]) {
        for (row, xr) in y.chunks_exact_mut(b.len()).zip(x.chunks_exact(b.len())) {
            for ((v, &xi), &bi) in row.iter_mut().zip(xr).zip(b) {
                *v = xi + bi;
            }
        }
    }
}

simd_kernel! {
    fn sum_rows(g: &[f32], acc: &mut [f32]) {
        for row in g.chunks_exact(acc.len()) {
            for (a, &v) in acc.iter_mut().zip(row) {
                *a += v;
            }
        }
    }
}

impl CustomOp2 for BiasAddOp {
    fn name(&self) -> &'static str {
        "fused-bias-add"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let (x, b) = (slice(s1, l1)?, slice(s2, l2)?);
        let n = b.len();
        if n == 0 || l1.shape().dims().last() != Some(&n) {
            return Err(err("bias-add: the bias does not match the last dimension"));
        }
        let mut y = vec![0f32; x.len()];
        y.par_chunks_mut(BIAS_ROWS * n)
            .zip(x.par_chunks(BIAS_ROWS * n))
            .for_each(|(yc, xc)| add_rows(xc, b, yc));
        Ok((CpuStorage::F32(y), l1.shape().clone()))
    }

    fn bwd(
        &self,
        _x: &Tensor,
        b: &Tensor,
        _res: &Tensor,
        grad: &Tensor,
    ) -> candle_core::Result<(Option<Tensor>, Option<Tensor>)> {
        let n = b.elem_count();
        let g = grad.contiguous()?;
        let db = {
            let (st, l) = g.storage_and_layout();
            let Storage::Cpu(cs) = &*st else {
                return Err(err("fused ops run on the CPU"));
            };
            slice(cs, l)?
                .par_chunks(BIAS_ROWS * n)
                .fold(
                    || vec![0f32; n],
                    |mut acc, gc| {
                        sum_rows(gc, &mut acc);
                        acc
                    },
                )
                .reduce(
                    || vec![0f32; n],
                    |mut a, c| {
                        a.iter_mut().zip(&c).for_each(|(x, y)| *x += y);
                        a
                    },
                )
        };
        Ok((
            Some(grad.clone()),
            Some(Tensor::from_vec(db, b.shape(), b.device())?),
        ))
    }
}

/// `x + b` over the last dimension: one fused op on the CPU when a gradient will flow,
/// `broadcast_add` elsewhere (without a backward pass candle's forward is as fast).
pub fn bias_add(x: &Tensor, b: &Tensor) -> candle_core::Result<Tensor> {
    if !x.device().is_cpu() || !(x.track_op() || b.track_op()) {
        return x.broadcast_add(b);
    }
    x.contiguous()?.apply_op2(&b.contiguous()?, BiasAddOp)
}

/// GELU, tanh approximation (as candle's `gelu`).
#[derive(Clone, Copy, Debug)]
pub struct GeluOp;

const SQRT_2_OVER_PI: f32 = 0.797_884_6;
const GELU_C: f32 = 0.044_715;

/// tanh as an odd rational function, a minimax fit on [-7.99, 7.99] (the one Eigen's
/// `ptanh_float` and XNNPACK use): `f32::tanh` is a libm call per element that the compiler
/// cannot vectorize, and it was an eighth of a transformer epoch. Branch-free (clamp, no early
/// return), so each lane of a vector runs the same code; plain `*` and `+`, since `mul_add`
/// is a libm call on CPUs without FMA. Max error against `f32::tanh` is a few
/// ulp (test `rational_tanh_is_within_a_few_ulp_of_libm`).
#[inline(always)]
fn tanh_rational(x: f32) -> f32 {
    const CLAMP: f32 = 7.998_811_7;
    const A1: f32 = 4.893_524_6e-3;
    const A3: f32 = 6.372_619_3e-4;
    const A5: f32 = 1.485_722_4e-5;
    const A7: f32 = 5.122_297e-8;
    const A9: f32 = -8.604_672e-11;
    const A11: f32 = 2.000_188e-13;
    const A13: f32 = -2.760_768_5e-16;
    const B0: f32 = 4.893_525e-3;
    const B2: f32 = 2.268_434_6e-3;
    const B4: f32 = 1.185_347_1e-4;
    const B6: f32 = 1.198_258_4e-6;
    let x = x.clamp(-CLAMP, CLAMP);
    let x2 = x * x;
    let p = x2 * A13 + A11;
    let p = x2 * p + A9;
    let p = x2 * p + A7;
    let p = x2 * p + A5;
    let p = x2 * p + A3;
    let p = x2 * p + A1;
    let q = x2 * B6 + B4;
    let q = x2 * q + B2;
    let q = x2 * q + B0;
    x * p / q
}

simd_kernel! {
    pub(super) fn gelu_chunk(x: &[f32], y: &mut [f32]) {
        for (yv, &v) in y.iter_mut().zip(x) {
            let t = tanh_rational(SQRT_2_OVER_PI * (v + GELU_C * v * v * v));
            *yv = 0.5 * v * (1.0 + t);
        }
    }
}

simd_kernel! {
    fn gelu_grad_chunk(x: &[f32], dy: &[f32], dx: &mut [f32]) {
        for ((g, &v), &d) in dx.iter_mut().zip(x).zip(dy) {
            let t = tanh_rational(SQRT_2_OVER_PI * (v + GELU_C * v * v * v));
            let du = SQRT_2_OVER_PI * (1.0 + 3.0 * GELU_C * v * v);
            *g = d * (0.5 * (1.0 + t) + 0.5 * v * (1.0 - t * t) * du);
        }
    }
}

const CHUNK: usize = 16 * 1024;

impl CustomOp1 for GeluOp {
    fn name(&self) -> &'static str {
        "fused-gelu"
    }

    fn cpu_fwd(&self, s: &CpuStorage, l: &Layout) -> candle_core::Result<(CpuStorage, Shape)> {
        let x = slice(s, l)?;
        let mut y = vec![0f32; x.len()];
        y.par_chunks_mut(CHUNK)
            .zip(x.par_chunks(CHUNK))
            .for_each(|(yc, xc)| gelu_chunk(xc, yc));
        Ok((CpuStorage::F32(y), l.shape().clone()))
    }

    fn bwd(&self, x: &Tensor, _res: &Tensor, grad: &Tensor) -> candle_core::Result<Option<Tensor>> {
        let (xv, dy) = (data(x)?, data(grad)?);
        let mut dx = vec![0f32; xv.len()];
        dx.par_chunks_mut(CHUNK)
            .zip(xv.par_chunks(CHUNK).zip(dy.par_chunks(CHUNK)))
            .for_each(|(dc, (xc, gc))| gelu_grad_chunk(xc, gc, dc));
        Ok(Some(Tensor::from_vec(dx, x.shape(), x.device())?))
    }
}

/// GELU (tanh approximation): one fused op on the CPU, [`composed_gelu`] on other devices.
pub fn gelu(x: &Tensor) -> candle_core::Result<Tensor> {
    if !x.device().is_cpu() {
        return composed_gelu(x);
    }
    x.contiguous()?.apply_op1(GeluOp)
}

/// candle's own GELU: the same function, a chain of elementwise ops backward.
pub fn composed_gelu(x: &Tensor) -> candle_core::Result<Tensor> {
    x.gelu()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reward::nn::FastRng;
    use candle_core::{DType, Device, Var};

    fn rand(rng: &mut FastRng, n: usize, scale: f32, shift: f32) -> Vec<f32> {
        (0..n)
            .map(|_| {
                ((rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0) * scale + shift
            })
            .collect()
    }

    fn assert_close(a: &Tensor, b: &Tensor, tol: f32, what: &str) -> candle_core::Result<()> {
        let diff = (a - b)?.abs()?.max_all()?.to_scalar::<f32>()?;
        assert!(diff < tol, "{what}: differs by {diff}");
        Ok(())
    }

    #[test]
    fn fused_layer_norm_matches_composed_forward_and_gradients() -> candle_core::Result<()> {
        let (n, d) = (150, 24);
        let mut rng = FastRng::new(3);
        let dev = Device::Cpu;
        let x = Var::from_vec(rand(&mut rng, n * d, 3.0, 1.5), (3, n / 3, d), &dev)?;
        let w = Var::from_vec(rand(&mut rng, d, 0.5, 1.0), d, &dev)?;
        let b = Var::from_vec(rand(&mut rng, d, 0.5, 0.0), d, &dev)?;
        let probe = Tensor::from_vec(rand(&mut rng, n * d, 1.0, 0.0), (3, n / 3, d), &dev)?;
        let got = layer_norm(x.as_tensor(), w.as_tensor(), b.as_tensor(), 1e-5)?;
        let want = composed_layer_norm(x.as_tensor(), w.as_tensor(), b.as_tensor(), 1e-5)?;
        // The composed version is the textbook formula, written out once more here.
        let xs = x.as_tensor();
        let mean = xs.mean_keepdim(D::Minus1)?;
        let xc = xs.broadcast_sub(&mean)?;
        let var = xc.sqr()?.mean_keepdim(D::Minus1)?;
        let by_hand = xc
            .broadcast_div(&(var + 1e-5)?.sqrt()?)?
            .broadcast_mul(w.as_tensor())?
            .broadcast_add(b.as_tensor())?;
        assert_close(&want, &by_hand, 1e-6, "composed")?;
        assert_close(&got, &want, 1e-5, "forward")?;
        let g1 = (&got * &probe)?.sum_all()?.backward()?;
        let g2 = (&want * &probe)?.sum_all()?.backward()?;
        for (name, v) in [("x", &x), ("w", &w), ("b", &b)] {
            assert_close(
                g1.get(v).expect("grad"),
                g2.get(v).expect("grad"),
                1e-4,
                name,
            )?;
        }
        Ok(())
    }

    #[test]
    fn rational_tanh_is_within_a_few_ulp_of_libm() {
        let mut worst = 0f32;
        let mut x = -12.0f32;
        while x < 12.0 {
            let (got, want) = (tanh_rational(x), x.tanh());
            worst = worst.max((got - want).abs() / want.abs().max(f32::MIN_POSITIVE));
            assert!(got.abs() <= 1.0, "tanh({x}) = {got} leaves [-1, 1]");
            x += 1e-3;
        }
        assert!(worst < 5.0 * f32::EPSILON, "relative error {worst}");
        assert_eq!(tanh_rational(0.0), 0.0);
        assert_eq!(tanh_rational(-0.0).to_bits(), (-0.0f32).to_bits());
    }

    #[test]
    fn fused_gelu_matches_candle_forward_and_gradient() -> candle_core::Result<()> {
        let mut rng = FastRng::new(4);
        let x = Var::from_vec(rand(&mut rng, 40_000, 4.0, 0.0), (200, 200), &Device::Cpu)?;
        let probe = Tensor::from_vec(rand(&mut rng, 40_000, 1.0, 0.0), (200, 200), &Device::Cpu)?;
        let got = gelu(x.as_tensor())?;
        let want = composed_gelu(x.as_tensor())?;
        assert_close(&got, &want, 1e-5, "forward")?;
        let g1 = (&got * &probe)?.sum_all()?.backward()?;
        let g2 = (&want * &probe)?.sum_all()?.backward()?;
        assert_close(
            g1.get(&x).expect("grad"),
            g2.get(&x).expect("grad"),
            1e-4,
            "dx",
        )
    }

    #[test]
    fn fused_bias_add_matches_broadcast_add_forward_and_gradients() -> candle_core::Result<()> {
        let mut rng = FastRng::new(5);
        let dev = Device::Cpu;
        // More rows than one task, not a multiple of it; a 3-D input as the transformer has.
        let (b0, t, n) = (3, 301, 37);
        let x = Var::from_vec(rand(&mut rng, b0 * t * n, 2.0, 0.5), (b0, t, n), &dev)?;
        let b = Var::from_vec(rand(&mut rng, n, 1.0, 0.0), n, &dev)?;
        let probe = Tensor::from_vec(rand(&mut rng, b0 * t * n, 1.0, 0.0), (b0, t, n), &dev)?;
        let got = bias_add(x.as_tensor(), b.as_tensor())?;
        let want = x.as_tensor().broadcast_add(b.as_tensor())?;
        assert_close(&got, &want, 1e-6, "forward")?;
        let g1 = (&got * &probe)?.sum_all()?.backward()?;
        let g2 = (&want * &probe)?.sum_all()?.backward()?;
        // The bias gradient sums 903 rows of magnitude ~1 (|db| ~ 30), in another order.
        for (name, v, tol) in [("x", &x, 1e-6), ("b", &b, 1e-4)] {
            assert_close(
                g1.get(v).expect("grad"),
                g2.get(v).expect("grad"),
                tol,
                name,
            )?;
        }
        assert!(bias_add(x.as_tensor(), &Tensor::zeros(n + 1, DType::F32, &dev)?).is_err());
        Ok(())
    }
}

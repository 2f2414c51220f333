//! A fused CPU 2-D convolution (forward and backward) for the CNN reward model and the
//! saliency net: im2col + one gemm per image, in both directions.
//!
//! Why: candle 0.11's CPU `conv2d` backward goes through `conv_transpose2d` and a generic
//! element-by-element kernel; a profile of a CNN epoch showed two thirds of the time in that
//! closure and under 6% in gemm, about 40x PyTorch's time per pair (#19). Here, per image,
//! the patches are laid out once as a `[C·K·K, OH·OW]` matrix and
//! - forward: `out[OC, OH·OW] = W[OC, C·K·K] · col`;
//! - backward: `dW += dout · colᵀ` (patches rebuilt, not kept), and only when the input
//!   needs a gradient, `dcol = Wᵀ · dout` scattered back onto the image (col2im).
//!
//! Images are spread over threads (whole images each, gemm single-threaded inside), the
//! weight gradient summed once per call. Same math as candle's `conv2d` (cross-correlation,
//! zero padding, stride, dilation, one group); [`conv2d`] uses it on CPU tensors and candle's
//! op elsewhere, and the tests hold the two equal, gradients included.

use candle_core::{CpuStorage, CustomOp2, Layout, Shape, Tensor};
use gemm::{Parallelism, gemm};
use rayon::prelude::*;

use super::ops::{data, err, slice};

/// Geometry of one convolution (square kernels, as the models use).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConvOp {
    pub stride: usize,
    pub padding: usize,
    pub dilation: usize,
}

/// Sizes of one call, from the input and weight shapes.
#[derive(Clone, Copy, Debug)]
struct Dims {
    n: usize,
    c: usize,
    h: usize,
    w: usize,
    oc: usize,
    k: usize,
    oh: usize,
    ow: usize,
}

impl Dims {
    /// Rows of the patch matrix.
    fn ckk(&self) -> usize {
        self.c * self.k * self.k
    }
    /// Output pixels per image.
    fn ohw(&self) -> usize {
        self.oh * self.ow
    }
}

impl ConvOp {
    fn dims(&self, x: &Shape, wt: &Shape) -> candle_core::Result<Dims> {
        let (n, c, h, w) = x.dims4()?;
        let (oc, wc, k, k2) = wt.dims4()?;
        if wc != c || k != k2 || self.stride == 0 || self.dilation == 0 {
            return Err(err("conv2d: input channels, kernel or stride do not fit"));
        }
        let span = self.dilation * (k - 1) + 1;
        let (ph, pw) = (h + 2 * self.padding, w + 2 * self.padding);
        if ph < span || pw < span {
            return Err(err("conv2d: the kernel does not fit the image"));
        }
        Ok(Dims {
            n,
            c,
            h,
            w,
            oc,
            k,
            oh: (ph - span) / self.stride + 1,
            ow: (pw - span) / self.stride + 1,
        })
    }

    /// The input row and column a patch entry reads, or `None` in the zero padding.
    #[inline(always)]
    fn source(&self, out: usize, tap: usize, size: usize) -> Option<usize> {
        (out * self.stride + tap * self.dilation)
            .checked_sub(self.padding)
            .filter(|&i| i < size)
    }

    /// One image's patch matrix `[C·K·K, OH·OW]` into `col`.
    fn im2col(&self, d: &Dims, img: &[f32], col: &mut [f32]) {
        let ohw = d.ohw();
        for c in 0..d.c {
            let plane = &img[c * d.h * d.w..(c + 1) * d.h * d.w];
            for ki in 0..d.k {
                for kj in 0..d.k {
                    let row = (c * d.k + ki) * d.k + kj;
                    let dst = &mut col[row * ohw..(row + 1) * ohw];
                    for oy in 0..d.oh {
                        let line = &mut dst[oy * d.ow..(oy + 1) * d.ow];
                        let Some(y) = self.source(oy, ki, d.h) else {
                            line.fill(0.0);
                            continue;
                        };
                        let src = &plane[y * d.w..(y + 1) * d.w];
                        let x0 = kj * self.dilation;
                        match (self.padding, self.stride) {
                            // Without padding every tap is inside the image: plain copies.
                            (0, 1) => line.copy_from_slice(&src[x0..x0 + d.ow]),
                            (0, s) => {
                                for (v, &p) in line.iter_mut().zip(src[x0..].iter().step_by(s)) {
                                    *v = p;
                                }
                            }
                            _ => {
                                for (ox, v) in line.iter_mut().enumerate() {
                                    *v = self.source(ox, kj, d.w).map_or(0.0, |x| src[x]);
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// Adds the patch-matrix gradient `dcol` onto one image's gradient.
    fn col2im(&self, d: &Dims, dcol: &[f32], dimg: &mut [f32]) {
        let ohw = d.ohw();
        for c in 0..d.c {
            let plane = &mut dimg[c * d.h * d.w..(c + 1) * d.h * d.w];
            for ki in 0..d.k {
                for kj in 0..d.k {
                    let row = (c * d.k + ki) * d.k + kj;
                    let src = &dcol[row * ohw..(row + 1) * ohw];
                    for oy in 0..d.oh {
                        let Some(y) = self.source(oy, ki, d.h) else {
                            continue;
                        };
                        let line = &src[oy * d.ow..(oy + 1) * d.ow];
                        let dst = &mut plane[y * d.w..(y + 1) * d.w];
                        if self.padding == 0 {
                            let x0 = kj * self.dilation;
                            let taps = dst[x0..].iter_mut().step_by(self.stride);
                            for (p, &g) in taps.zip(line) {
                                *p += g;
                            }
                            continue;
                        }
                        for (ox, &g) in line.iter().enumerate() {
                            if let Some(x) = self.source(ox, kj, d.w) {
                                dst[x] += g;
                            }
                        }
                    }
                }
            }
        }
    }
}

/// `dst[m, n] (+)= lhs[m, k] · rhs[k, n]`, each operand given by its (row, column) strides.
#[allow(clippy::too_many_arguments)]
pub(crate) fn matmul(
    m: usize,
    n: usize,
    k: usize,
    dst: &mut [f32],
    accumulate: bool,
    lhs: &[f32],
    lhs_rs: usize,
    lhs_cs: usize,
    rhs: &[f32],
    rhs_rs: usize,
    rhs_cs: usize,
) {
    debug_assert!(dst.len() >= m * n);
    debug_assert!(m == 0 || k == 0 || lhs.len() > (m - 1) * lhs_rs + (k - 1) * lhs_cs);
    debug_assert!(n == 0 || k == 0 || rhs.len() > (k - 1) * rhs_rs + (n - 1) * rhs_cs);
    if m == 0 || n == 0 || k == 0 {
        return;
    }
    // SAFETY: the debug assertions above spell out the bounds every caller keeps: `dst` is a
    // row-major m×n block and each operand's last element is inside its slice.
    unsafe {
        gemm(
            m,
            n,
            k,
            dst.as_mut_ptr(),
            1,
            n as isize,
            accumulate,
            lhs.as_ptr(),
            lhs_cs as isize,
            lhs_rs as isize,
            rhs.as_ptr(),
            rhs_cs as isize,
            rhs_rs as isize,
            if accumulate { 1.0 } else { 0.0 },
            1.0,
            false,
            false,
            false,
            Parallelism::None,
        );
    }
}

/// Images per parallel task: enough work per task, few partial weight gradients.
const IMAGES: usize = 4;

impl CustomOp2 for ConvOp {
    fn name(&self) -> &'static str {
        "fused-conv2d"
    }

    fn cpu_fwd(
        &self,
        s1: &CpuStorage,
        l1: &Layout,
        s2: &CpuStorage,
        l2: &Layout,
    ) -> candle_core::Result<(CpuStorage, Shape)> {
        let d = self.dims(l1.shape(), l2.shape())?;
        let (x, wt) = (slice(s1, l1)?, slice(s2, l2)?);
        let (img, out) = (d.c * d.h * d.w, d.oc * d.ohw());
        let mut y = vec![0f32; d.n * out];
        y.par_chunks_mut(IMAGES * out)
            .zip(x.par_chunks(IMAGES * img))
            .for_each(|(yc, xc)| {
                let mut col = vec![0f32; d.ckk() * d.ohw()];
                for (yi, xi) in yc.chunks_exact_mut(out).zip(xc.chunks_exact(img)) {
                    self.im2col(&d, xi, &mut col);
                    let (ckk, ohw) = (d.ckk(), d.ohw());
                    matmul(d.oc, ohw, ckk, yi, false, wt, ckk, 1, &col, ohw, 1);
                }
            });
        let shape = Shape::from((d.n, d.oc, d.oh, d.ow));
        Ok((CpuStorage::F32(y), shape))
    }

    fn bwd(
        &self,
        x: &Tensor,
        wt: &Tensor,
        _res: &Tensor,
        grad: &Tensor,
    ) -> candle_core::Result<(Option<Tensor>, Option<Tensor>)> {
        let d = self.dims(x.shape(), wt.shape())?;
        let (xv, wv, dy) = (data(x)?, data(wt)?, data(grad)?);
        let (img, out, ckk) = (d.c * d.h * d.w, d.oc * d.ohw(), d.ckk());
        // Images (the first layer's input) need no gradient: skip the col2im half.
        let want_dx = x.track_op();
        let mut dx = vec![0f32; if want_dx { xv.len() } else { 0 }];
        let dw = if want_dx {
            dx.par_chunks_mut(IMAGES * img)
                .zip(xv.par_chunks(IMAGES * img).zip(dy.par_chunks(IMAGES * out)))
                .map(|(dxc, (xc, dyc))| self.backward_images(&d, &wv, xc, dyc, Some(dxc)))
                .reduce(|| vec![0f32; d.oc * ckk], add)
        } else {
            xv.par_chunks(IMAGES * img)
                .zip(dy.par_chunks(IMAGES * out))
                .map(|(xc, dyc)| self.backward_images(&d, &wv, xc, dyc, None))
                .reduce(|| vec![0f32; d.oc * ckk], add)
        };
        let dx = want_dx
            .then(|| Tensor::from_vec(dx, x.shape(), x.device()))
            .transpose()?;
        Ok((dx, Some(Tensor::from_vec(dw, wt.shape(), wt.device())?)))
    }
}

fn add(mut a: Vec<f32>, b: Vec<f32>) -> Vec<f32> {
    a.iter_mut().zip(&b).for_each(|(x, y)| *x += y);
    a
}

impl ConvOp {
    /// A few images' backward: their weight gradient, and their input gradient into `dx`.
    fn backward_images(
        &self,
        d: &Dims,
        w: &[f32],
        xs: &[f32],
        dys: &[f32],
        mut dx: Option<&mut [f32]>,
    ) -> Vec<f32> {
        let (img, out, ckk, ohw) = (d.c * d.h * d.w, d.oc * d.ohw(), d.ckk(), d.ohw());
        let mut dw = vec![0f32; d.oc * ckk];
        let mut col = vec![0f32; ckk * ohw];
        let mut dcol = vec![0f32; if dx.is_some() { ckk * ohw } else { 0 }];
        for (i, (xi, dyi)) in xs.chunks_exact(img).zip(dys.chunks_exact(out)).enumerate() {
            self.im2col(d, xi, &mut col);
            // dW[OC, CKK] += dy[OC, OHW] · colᵀ (col read transposed through its strides).
            matmul(d.oc, ckk, ohw, &mut dw, true, dyi, ohw, 1, &col, 1, ohw);
            if let Some(dx) = dx.as_deref_mut() {
                // dcol[CKK, OHW] = Wᵀ · dy.
                matmul(ckk, ohw, d.oc, &mut dcol, false, w, 1, ckk, dyi, ohw, 1);
                self.col2im(d, &dcol, &mut dx[i * img..(i + 1) * img]);
            }
        }
        dw
    }
}

/// A 2-D convolution (with bias) of `x` `[N, C, H, W]` by `w` `[OC, C, K, K]`: the fused op
/// on CPU tensors, candle's `conv2d` elsewhere (and when `fused` is false).
pub fn conv2d(
    x: &Tensor,
    w: &Tensor,
    b: Option<&Tensor>,
    op: ConvOp,
    fused: bool,
) -> candle_core::Result<Tensor> {
    let y = if fused && x.device().is_cpu() {
        x.contiguous()?.apply_op2(&w.contiguous()?, op)?
    } else {
        x.conv2d(w, op.padding, op.stride, op.dilation, 1)?
    };
    match b {
        Some(b) => y.broadcast_add(&b.reshape((1, b.dim(0)?, 1, 1))?),
        None => Ok(y),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{Device, Var};

    fn close(a: &Tensor, b: &Tensor, what: &str) {
        let (a, b) = (
            a.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
            b.flatten_all().unwrap().to_vec1::<f32>().unwrap(),
        );
        assert_eq!(a.len(), b.len(), "{what}");
        let scale = b.iter().fold(1e-3f32, |m, v| m.max(v.abs()));
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0f32, f32::max);
        assert!(
            worst <= 1e-4 * scale,
            "{what}: off by {worst} (scale {scale})"
        );
    }

    #[test]
    fn fused_conv_equals_candles_forward_and_backward() {
        let dev = Device::Cpu;
        // Nature-DQN's layers on a small frame, and the saliency net's padded dilated ones.
        let cases = [
            (
                5,
                2,
                36,
                32,
                8,
                8,
                ConvOp {
                    stride: 4,
                    padding: 0,
                    dilation: 1,
                },
            ),
            (
                3,
                8,
                9,
                9,
                6,
                4,
                ConvOp {
                    stride: 2,
                    padding: 0,
                    dilation: 1,
                },
            ),
            (
                2,
                6,
                7,
                7,
                5,
                3,
                ConvOp {
                    stride: 1,
                    padding: 0,
                    dilation: 1,
                },
            ),
            (
                3,
                2,
                10,
                11,
                4,
                3,
                ConvOp {
                    stride: 1,
                    padding: 2,
                    dilation: 2,
                },
            ),
            (
                2,
                3,
                8,
                8,
                2,
                1,
                ConvOp {
                    stride: 1,
                    padding: 0,
                    dilation: 1,
                },
            ),
        ];
        for (i, &(n, c, h, w, oc, k, op)) in cases.iter().enumerate() {
            let x =
                Var::from_tensor(&Tensor::randn(0f32, 1.0, (n, c, h, w), &dev).unwrap()).unwrap();
            let wt =
                Var::from_tensor(&Tensor::randn(0f32, 0.3, (oc, c, k, k), &dev).unwrap()).unwrap();
            let b = Var::from_tensor(&Tensor::randn(0f32, 0.3, oc, &dev).unwrap()).unwrap();
            let yf = conv2d(&x, &wt, Some(&b), op, true).unwrap();
            let yc = conv2d(&x, &wt, Some(&b), op, false).unwrap();
            close(&yf, &yc, &format!("case {i} forward"));
            // A non-uniform loss, so every output's gradient differs.
            let mix = Tensor::randn(0f32, 1.0, yf.shape(), &dev).unwrap();
            let gf = (yf * &mix).unwrap().sum_all().unwrap().backward().unwrap();
            let gc = (yc * &mix).unwrap().sum_all().unwrap().backward().unwrap();
            for (v, name) in [
                (x.as_tensor(), "dx"),
                (wt.as_tensor(), "dw"),
                (b.as_tensor(), "db"),
            ] {
                close(
                    gf.get(v).unwrap(),
                    gc.get(v).unwrap(),
                    &format!("case {i} {name}"),
                );
            }
        }
    }

    #[test]
    fn inputs_without_gradients_get_none_and_bad_shapes_fail() {
        let dev = Device::Cpu;
        let x = Tensor::randn(0f32, 1.0, (2, 1, 12, 12), &dev).unwrap();
        let wt = Var::from_tensor(&Tensor::randn(0f32, 0.3, (3, 1, 4, 4), &dev).unwrap()).unwrap();
        let op = ConvOp {
            stride: 2,
            padding: 0,
            dilation: 1,
        };
        let g = conv2d(&x, &wt, None, op, true)
            .unwrap()
            .sum_all()
            .unwrap()
            .backward()
            .unwrap();
        assert!(g.get(&x).is_none());
        assert!(g.get(wt.as_tensor()).is_some());
        let big = Tensor::zeros((1, 1, 3, 3), candle_core::DType::F32, &dev).unwrap();
        assert!(
            conv2d(&big, &wt, None, op, true).is_err(),
            "4x4 kernel on 3x3"
        );
    }
}

//! Visual feedback: the saliency predictor trained on box masks.

use super::*;

/// Box masks of `frames` as `[B, H, W]` on `device`.
pub fn box_masks(set: &VisualSet, frames: &[usize], device: &Device) -> Result<Tensor> {
    let Observations::Image { height, width, .. } = &set.steps.obs else {
        return Err(data_err("visual feedback needs image observations"));
    };
    let (h, w) = (*height, *width);
    let mut m = vec![0f32; frames.len() * h * w];
    for (n, &f) in frames.iter().enumerate() {
        for b in &set.frames[f].boxes {
            b.paint(&mut m[n * h * w..(n + 1) * h * w], h, w);
        }
    }
    Ok(Tensor::from_vec(m, (frames.len(), h, w), device)?)
}

fn frame_images(set: &VisualSet, frames: &[usize], device: &Device) -> Result<Tensor> {
    let starts: Vec<usize> = frames.iter().map(|&f| set.frames[f].step).collect();
    crate::reward::model::image_rows(&set.steps, &starts, 1, device)
}

/// Mean IoU of maps thresholded at 0.5 against masks (an empty union counts as 1).
pub fn mean_iou(maps: &Tensor, masks: &Tensor) -> Result<f64> {
    let p = maps.flatten_from(1)?.to_vec2::<f32>()?;
    let t = masks.flatten_from(1)?.to_vec2::<f32>()?;
    let mut sum = 0f64;
    for (a, b) in p.iter().zip(&t) {
        let (mut inter, mut uni) = (0usize, 0usize);
        for (&x, &y) in a.iter().zip(b) {
            let (x, y) = (x >= 0.5, y >= 0.5);
            inter += (x && y) as usize;
            uni += (x || y) as usize;
        }
        sum += if uni == 0 {
            1.0
        } else {
            inter as f64 / uni as f64
        };
    }
    Ok(sum / p.len().max(1) as f64)
}

pub(super) fn train_visual(set: &VisualSet, run: &mut Run) -> Result<(Model, Task, usize, usize)> {
    set.validate()?;
    let cfg = run.cfg;
    let Observations::Image { channels, .. } = &set.steps.obs else {
        return Err(data_err("visual feedback needs image observations"));
    };
    let channels = *channels;
    let device = run.device;
    let (train_idx, val_idx) = split_indices(set.frames.len(), cfg.val_fraction, cfg.seed);
    let (net, params) = build_fresh(member_seed(cfg.seed, 0), device, |vb| {
        SaliencyNet::new(vb, &cfg.saliency, channels)
    })?;
    let vars = vec![params.vars()?];
    run_epochs(
        run,
        "reward",
        cfg.epochs,
        vars,
        train_idx.len(),
        cfg.seed,
        |_, chunk, _| {
            let frames: Vec<usize> = chunk.iter().map(|&j| train_idx[j]).collect();
            let x = frame_images(set, &frames, device)?;
            let y = box_masks(set, &frames, device)?;
            Ok(Some(losses::saliency_bce(&net.logits(&x)?, &y)?))
        },
        || {
            if val_idx.is_empty() {
                return Ok(Metrics::default());
            }
            let x = frame_images(set, &val_idx, device)?;
            let y = box_masks(set, &val_idx, device)?;
            let logits = net.logits(&x)?;
            let loss = losses::saliency_bce(&logits, &y)?.to_scalar::<f32>()? as f64;
            let iou = mean_iou(&candle_nn::ops::sigmoid(&logits)?, &y)?;
            Ok(Metrics {
                loss: Some(loss),
                accuracy: Some(iou),
                decisive: None,
                count: val_idx.len(),
            })
        },
    )?;
    let (net, params) = build_frozen(params.tensors()?, device, |vb| {
        SaliencyNet::new(vb, &cfg.saliency, channels)
    })?;
    Ok((
        Model::Saliency(SaliencyModel {
            net,
            params,
            channels,
        }),
        Task::Visual,
        train_idx.len(),
        val_idx.len(),
    ))
}

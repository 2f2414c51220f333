//! Comparative epochs on the fused CPU kernels (MLP and CNN ensembles): the same batches,
//! shuffles, loss and update as the candle loop in the parent, without its graph.

use super::*;

/// Comparative training of an MLP ensemble on the fused CPU kernels: the same batches (same
/// shuffles), loss and update as the candle path of [`run_epochs`], several times faster.
pub(super) fn fused_comparative_epochs(
    run: &mut Run,
    ens: &RewardEnsemble,
    set: &PairSet,
    train_idx: &[usize],
    val_idx: &[usize],
) -> Result<()> {
    let cfg = run.cfg;
    let mut trainers = (0..ens.len())
        .map(|i| {
            let net = ens
                .fused_member(i)?
                .ok_or_else(|| config_err("member is not a fused MLP"))?;
            Ok(FusedTrainer::new(net, cfg.lr, cfg.weight_decay))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut shuffles = shuffle_rngs(cfg.seed, trainers.len());
    let len = set.seg_len;
    let val_starts0: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start0).collect();
    let val_starts1: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start1).collect();
    let val_labels: Vec<[f32; 2]> = val_idx.iter().map(|&i| set.pairs[i].label).collect();
    for epoch in 1..=cfg.epochs {
        let (mut loss_sum, mut batches) = (0f64, 0usize);
        for (m, trainer) in trainers.iter_mut().enumerate() {
            let mut order: Vec<usize> = (0..train_idx.len()).collect();
            order.shuffle(&mut shuffles[m]);
            for chunk in order.chunks(cfg.batch_size) {
                if run.cancel.load(Ordering::Relaxed) {
                    return Err(RewardError::Cancelled);
                }
                let pairs: Vec<_> = chunk.iter().map(|&j| set.pairs[train_idx[j]]).collect();
                // The fused trainer's layout: each pair's segment 0, then its segment 1.
                let starts: Vec<usize> = pairs.iter().flat_map(|p| [p.start0, p.start1]).collect();
                let x = vector_rows(&set.steps, &starts, len, None)?;
                let labels: Vec<[f32; 2]> = pairs.iter().map(|p| p.label).collect();
                let value = trainer.step_bradley_terry(&x, len, &labels)?;
                check_finite(value, epoch)?;
                loss_sum += value;
                batches += 1;
            }
        }
        let metrics = if val_idx.is_empty() {
            Metrics::default()
        } else {
            let nets: Vec<&FusedMlp> = trainers.iter().map(|t| &t.net).collect();
            let s0 = fused_scores(&nets, &set.steps, &val_starts0, len)?;
            let s1 = fused_scores(&nets, &set.steps, &val_starts1, len)?;
            comparative_metrics(&s0, &s1, &val_labels, cfg.tie_band)
        };
        run.end_epoch("reward", epoch, cfg.epochs, loss_sum, batches, metrics)?;
    }
    for (i, t) in trainers.iter().enumerate() {
        t.net.store(&ens.member_named_vars(i)?, &cfg.mlp)?;
    }
    Ok(())
}

/// Comparative training of a CNN ensemble on the fused CPU kernels of
/// [`crate::reward::fused::cnn`]: the same batches (same shuffles), loss and update as the candle
/// path, frames read from the dataset's bytes.
pub(super) fn fused_cnn_comparative_epochs(
    run: &mut Run,
    ens: &RewardEnsemble,
    set: &PairSet,
    train_idx: &[usize],
    val_idx: &[usize],
) -> Result<()> {
    let cfg = run.cfg;
    let Observations::Image { data, .. } = &set.steps.obs else {
        return Err(data_err("image observations expected"));
    };
    let mut trainers = (0..ens.len())
        .map(|i| {
            let net = ens
                .fused_cnn_member(i)?
                .ok_or_else(|| config_err("member is not a fused CNN"))?;
            Ok(FusedCnnTrainer::new(net, cfg.lr, cfg.weight_decay))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut shuffles = shuffle_rngs(cfg.seed, trainers.len());
    let len = set.seg_len;
    let val_starts0: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start0).collect();
    let val_starts1: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start1).collect();
    let val_labels: Vec<[f32; 2]> = val_idx.iter().map(|&i| set.pairs[i].label).collect();
    for epoch in 1..=cfg.epochs {
        let (mut loss_sum, mut batches) = (0f64, 0usize);
        for (m, trainer) in trainers.iter_mut().enumerate() {
            let mut order: Vec<usize> = (0..train_idx.len()).collect();
            order.shuffle(&mut shuffles[m]);
            for chunk in order.chunks(cfg.batch_size) {
                if run.cancel.load(Ordering::Relaxed) {
                    return Err(RewardError::Cancelled);
                }
                let pairs: Vec<_> = chunk.iter().map(|&j| set.pairs[train_idx[j]]).collect();
                let starts: Vec<[usize; 2]> = pairs.iter().map(|p| [p.start0, p.start1]).collect();
                let labels: Vec<[f32; 2]> = pairs.iter().map(|p| p.label).collect();
                let value = trainer.step_bradley_terry(data, &starts, len, &labels)?;
                check_finite(value, epoch)?;
                loss_sum += value;
                batches += 1;
            }
        }
        let metrics = if val_idx.is_empty() {
            Metrics::default()
        } else {
            let (mut s0, mut s1) = (vec![0f32; val_idx.len()], vec![0f32; val_idx.len()]);
            let k = trainers.len() as f32;
            for t in &trainers {
                for (acc, starts) in [(&mut s0, &val_starts0), (&mut s1, &val_starts1)] {
                    let s = t.net.segment_scores(data, starts, len)?;
                    acc.iter_mut().zip(s).for_each(|(a, v)| *a += v / k);
                }
            }
            comparative_metrics(&s0, &s1, &val_labels, cfg.tie_band)
        };
        run.end_epoch("reward", epoch, cfg.epochs, loss_sum, batches, metrics)?;
    }
    for (i, t) in trainers.iter().enumerate() {
        t.net.store(&ens.member_named_vars(i)?, &cfg.cnn)?;
    }
    Ok(())
}

/// Ensemble-mean segment scores on the fused kernels.
fn fused_scores(
    nets: &[&FusedMlp],
    steps: &Steps,
    starts: &[usize],
    len: usize,
) -> Result<Vec<f32>> {
    let mut out = Vec::with_capacity(starts.len());
    let k = nets.len() as f32;
    let mut r = Vec::new();
    for chunk in starts.chunks(256) {
        let x = vector_rows(steps, chunk, len, None)?;
        let mut acc = vec![0f32; chunk.len()];
        r.resize(chunk.len() * len, 0.0);
        for net in nets {
            net.predict(&x, &mut r);
            for (a, seg) in acc.iter_mut().zip(r.chunks_exact(len)) {
                *a += seg.iter().sum::<f32>() / k;
            }
        }
        out.extend(acc);
    }
    Ok(out)
}

//! Comparative epochs on the fused CPU kernels (MLP and CNN ensembles): the same batches,
//! shuffles, loss and update as the candle loop of [`run_epochs`], without its graph.

use super::*;
use crate::reward::data::Pair;

/// What the shared epoch loop needs of one fused ensemble member.
trait FusedMember {
    /// One Bradley–Terry step on `pairs`; the batch loss before the update.
    fn step(&mut self, set: &PairSet, pairs: &[Pair]) -> Result<f64>;
    /// This member's segment scores for segments starting at `starts`.
    fn scores(&self, set: &PairSet, starts: &[usize]) -> Result<Vec<f32>>;
}

impl FusedMember for FusedTrainer {
    fn step(&mut self, set: &PairSet, pairs: &[Pair]) -> Result<f64> {
        // The fused trainer's layout: each pair's segment 0, then its segment 1.
        let starts: Vec<usize> = pairs.iter().flat_map(|p| [p.start0, p.start1]).collect();
        let x = vector_rows(&set.steps, &starts, set.seg_len, None)?;
        let labels: Vec<[f32; 2]> = pairs.iter().map(|p| p.label).collect();
        self.step_bradley_terry(&x, set.seg_len, &labels)
    }

    fn scores(&self, set: &PairSet, starts: &[usize]) -> Result<Vec<f32>> {
        let len = set.seg_len;
        let mut out = Vec::with_capacity(starts.len());
        let mut r = Vec::new();
        for chunk in starts.chunks(256) {
            let x = vector_rows(&set.steps, chunk, len, None)?;
            r.resize(chunk.len() * len, 0.0);
            self.net.predict(&x, &mut r);
            out.extend(r.chunks_exact(len).map(|seg| seg.iter().sum::<f32>()));
        }
        Ok(out)
    }
}

/// The dataset's frames, for the CNN kernels (which read them in place).
fn frames(set: &PairSet) -> Result<&[u8]> {
    match &set.steps.obs {
        Observations::Image { data, .. } => Ok(data),
        Observations::Vector { .. } => Err(data_err("image observations expected")),
    }
}

impl FusedMember for FusedCnnTrainer {
    fn step(&mut self, set: &PairSet, pairs: &[Pair]) -> Result<f64> {
        let starts: Vec<[usize; 2]> = pairs.iter().map(|p| [p.start0, p.start1]).collect();
        let labels: Vec<[f32; 2]> = pairs.iter().map(|p| p.label).collect();
        self.step_bradley_terry(frames(set)?, &starts, set.seg_len, &labels)
    }

    fn scores(&self, set: &PairSet, starts: &[usize]) -> Result<Vec<f32>> {
        self.net.segment_scores(frames(set)?, starts, set.seg_len)
    }
}

/// Comparative training of an MLP ensemble on the fused CPU kernels of
/// [`crate::reward::fused`], several times faster than the candle graph.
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
    fused_epochs(run, set, train_idx, val_idx, &mut trainers)?;
    for (i, t) in trainers.iter().enumerate() {
        t.net.store(&ens.member_named_vars(i)?, &cfg.mlp)?;
    }
    Ok(())
}

/// Comparative training of a CNN ensemble on the fused CPU kernels of
/// [`crate::reward::fused::cnn`], frames read from the dataset's bytes.
pub(super) fn fused_cnn_comparative_epochs(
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
                .fused_cnn_member(i)?
                .ok_or_else(|| config_err("member is not a fused CNN"))?;
            Ok(FusedCnnTrainer::new(net, cfg.lr, cfg.weight_decay))
        })
        .collect::<Result<Vec<_>>>()?;
    fused_epochs(run, set, train_idx, val_idx, &mut trainers)?;
    for (i, t) in trainers.iter().enumerate() {
        t.net.store(&ens.member_named_vars(i)?, &cfg.cnn)?;
    }
    Ok(())
}

/// The epoch loop: each member in turn over its own shuffle of the training pairs, then the
/// validation metrics from the ensemble-mean scores.
fn fused_epochs<T: FusedMember>(
    run: &mut Run,
    set: &PairSet,
    train_idx: &[usize],
    val_idx: &[usize],
    trainers: &mut [T],
) -> Result<()> {
    let cfg = run.cfg;
    let mut shuffles = shuffle_rngs(cfg.seed, trainers.len());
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
                let pairs: Vec<Pair> = chunk.iter().map(|&j| set.pairs[train_idx[j]]).collect();
                let value = trainer.step(set, &pairs)?;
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
            for t in trainers.iter() {
                for (acc, starts) in [(&mut s0, &val_starts0), (&mut s1, &val_starts1)] {
                    let s = t.scores(set, starts)?;
                    acc.iter_mut().zip(s).for_each(|(a, v)| *a += v / k);
                }
            }
            comparative_metrics(&s0, &s1, &val_labels, cfg.tie_band)
        };
        run.end_epoch("reward", epoch, cfg.epochs, loss_sum, batches, metrics)?;
    }
    Ok(())
}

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

/// Comparative training on the fused CPU kernels when the ensemble has them (an MLP or a CNN
/// with `fused_cpu`, on the CPU): several times faster than the candle graph, the trained
/// weights written back into the ensemble's variables. `Ok(false)`: the candle loop runs it.
pub(super) fn fused_comparative(
    run: &mut Run,
    ens: &RewardEnsemble,
    set: &PairSet,
    train_idx: &[usize],
    val_idx: &[usize],
) -> Result<bool> {
    let (lr, wd) = (run.cfg.lr, run.cfg.weight_decay);
    let mlps = members(
        ens,
        |i| ens.fused_member(i),
        |n| FusedTrainer::new(n, lr, wd),
    )?;
    if let Some(mut trainers) = mlps {
        fused_epochs(run, set, train_idx, val_idx, &mut trainers)?;
        for (i, t) in trainers.iter().enumerate() {
            t.net.store(&ens.member_named_vars(i)?, &run.cfg.mlp)?;
        }
        return Ok(true);
    }
    let cnns = members(
        ens,
        |i| ens.fused_cnn_member(i),
        |n| FusedCnnTrainer::new(n, lr, wd),
    )?;
    if let Some(mut trainers) = cnns {
        fused_epochs(run, set, train_idx, val_idx, &mut trainers)?;
        for (i, t) in trainers.iter().enumerate() {
            t.net.store(&ens.member_named_vars(i)?, &run.cfg.cnn)?;
        }
        return Ok(true);
    }
    Ok(false)
}

/// Every member's trainer, or `None` when the members are not of this fused kind.
fn members<N, T>(
    ens: &RewardEnsemble,
    get: impl Fn(usize) -> Result<Option<N>>,
    new: impl Fn(N) -> T,
) -> Result<Option<Vec<T>>> {
    (0..ens.len())
        .map(|i| Ok(get(i)?.map(&new)))
        .collect::<Result<Option<Vec<_>>>>()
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

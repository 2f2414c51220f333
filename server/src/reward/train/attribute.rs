//! Attribute feedback: the attribute-strength model and the conditioned reward it trains.

use super::*;

fn zeta_targets(labels: &[&Vec<[f32; 2]>], device: &Device) -> Result<Tensor> {
    let b = labels.len();
    let k = labels.first().map_or(0, |l| l.len());
    let flat: Vec<f32> = labels
        .iter()
        .flat_map(|l| l.iter().flat_map(|y| y.iter().copied()))
        .collect();
    Ok(Tensor::from_vec(flat, (b, k, 2), device)?)
}

pub(super) fn train_attribute(
    set: &AttributeSet,
    run: &mut Run,
) -> Result<(Model, Task, usize, usize)> {
    set.validate()?;
    let cfg = run.cfg;
    if cfg.kind != ModelKind::Mlp {
        return Err(config_err(
            "the attribute-conditioned reward model is an mlp",
        ));
    }
    if !matches!(set.steps.obs, Observations::Vector { .. }) {
        return Err(data_err("attribute feedback needs vector observations"));
    }
    let k = set.attributes.len();
    let len = set.seg_len;
    let (train_idx, val_idx) = split_indices(set.pairs.len(), cfg.val_fraction, cfg.seed);
    let in_dim = set.steps.obs.step_size() + set.steps.act_dim;

    // Stage 1: ζ from the per-attribute comparisons.
    let zeta_cfg = crate::reward::config::MlpConfig {
        hidden: cfg.attribute.zeta_hidden.clone(),
        output_tanh: false,
        ..cfg.mlp.clone()
    };
    let device = run.device;
    let (net, params) = build_fresh(member_seed(cfg.seed, 1000), device, |vb| {
        RewardMlp::with_outputs(vb, &zeta_cfg, in_dim, k)
    })?;
    let mut zeta = ZetaModel {
        net,
        params,
        norm: AttributeNorm {
            min: vec![0.0; k],
            max: vec![1.0; k],
        },
    };
    let vars = vec![zeta.params.vars()?];
    {
        let zeta_ref = &zeta;
        run_epochs(
            run,
            "attribute_strength",
            cfg.attribute.zeta_epochs,
            vars,
            train_idx.len(),
            cfg.seed ^ 0x2E7A,
            |_, chunk, _| {
                let pairs: Vec<_> = chunk.iter().map(|&j| &set.pairs[train_idx[j]]).collect();
                let s0: Vec<usize> = pairs.iter().map(|p| p.start0).collect();
                let s1: Vec<usize> = pairs.iter().map(|p| p.start1).collect();
                let z0 = zeta_ref.raw(&set.steps, &s0, len)?;
                let z1 = zeta_ref.raw(&set.steps, &s1, len)?;
                let y = zeta_targets(&pairs.iter().map(|p| &p.labels).collect::<Vec<_>>(), device)?;
                Ok(Some(losses::attribute_strength(&z0, &z1, &y)?))
            },
            || {
                if val_idx.is_empty() {
                    return Ok(Metrics::default());
                }
                let s0: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start0).collect();
                let s1: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start1).collect();
                let z0 = zeta_ref.raw(&set.steps, &s0, len)?.to_vec2::<f32>()?;
                let z1 = zeta_ref.raw(&set.steps, &s1, len)?.to_vec2::<f32>()?;
                let (mut ok, mut total) = (0usize, 0usize);
                for (n, &i) in val_idx.iter().enumerate() {
                    for (a, y) in set.pairs[i].labels.iter().enumerate() {
                        if (y[0] - y[1]).abs() > 1e-6 {
                            total += 1;
                            if (y[0] > y[1]) == (z0[n][a] > z1[n][a]) {
                                ok += 1;
                            }
                        }
                    }
                }
                Ok(Metrics {
                    loss: None,
                    accuracy: (total > 0).then(|| ok as f64 / total as f64),
                    decisive: None,
                    count: val_idx.len(),
                })
            },
        )?;
    }
    // Freeze ζ and normalise with the range over every labelled segment.
    let (net, params) = build_frozen(zeta.params.tensors()?, device, |vb| {
        RewardMlp::with_outputs(vb, &zeta_cfg, in_dim, k)
    })?;
    zeta.net = net;
    zeta.params = params;
    let all_starts: Vec<usize> = set
        .pairs
        .iter()
        .flat_map(|p| [p.start0, p.start1])
        .collect();
    let mut lo = vec![f32::INFINITY; k];
    let mut hi = vec![f32::NEG_INFINITY; k];
    let mut raw_all = Vec::with_capacity(all_starts.len());
    for chunk in all_starts.chunks(cfg.batch_size.max(1) * 2) {
        for row in zeta.raw(&set.steps, chunk, len)?.to_vec2::<f32>()? {
            for a in 0..k {
                lo[a] = lo[a].min(row[a]);
                hi[a] = hi[a].max(row[a]);
            }
            raw_all.push(row);
        }
    }
    zeta.norm = AttributeNorm { min: lo, max: hi };
    let strengths: Vec<Vec<f32>> = raw_all.iter().map(|r| zeta.norm.apply(r)).collect();

    // Stage 2: the conditioned reward model distilled from pseudo-labels.
    let spec = input_spec(&set.steps, len, k);
    let ens = RewardEnsemble::new(cfg, spec, device)?;
    let index = StepIndex::new(&set.steps);
    let vars = (0..ens.len())
        .map(|i| ens.member_vars(i))
        .collect::<Result<Vec<_>>>()?;
    let mut target_rng = ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x007A_26E7);
    let draw = |rng: &mut ChaCha8Rng| -> Vec<f32> {
        if set.targets.is_empty() {
            (0..k).map(|_| rng.r#gen::<f32>()).collect()
        } else {
            set.targets[rng.gen_range(0..set.targets.len())].clone()
        }
    };
    let val_targets: Vec<Vec<f32>> = val_idx.iter().map(|_| draw(&mut target_rng)).collect();
    let per_pair = cfg.attribute.targets_per_pair.max(1);
    run_epochs(
        run,
        "reward",
        cfg.epochs,
        vars,
        train_idx.len(),
        cfg.seed,
        |m, chunk, rng| {
            let mut s0 = Vec::new();
            let mut s1 = Vec::new();
            let mut cond = Vec::new();
            let mut labels = Vec::new();
            let mut trng = ChaCha8Rng::seed_from_u64(rng.next_u64());
            for &j in chunk {
                let i = train_idx[j];
                for _ in 0..per_pair {
                    let t = draw(&mut trng);
                    labels.push(losses::attribute_pseudo_label(
                        &strengths[2 * i],
                        &strengths[2 * i + 1],
                        &t,
                    ));
                    s0.push(set.pairs[i].start0);
                    s1.push(set.pairs[i].start1);
                    cond.push(t);
                }
            }
            let b = s0.len();
            let starts: Vec<usize> = s0.into_iter().chain(s1).collect();
            let cond2: Vec<Vec<f32>> = cond.iter().chain(cond.iter()).cloned().collect();
            let scores =
                ens.member_scores(m, &set.steps, &index, &starts, Some(&cond2), Some(rng))?;
            Ok(Some(losses::bradley_terry(
                &pair_scores(&scores, b)?,
                &pair_target(&labels, device)?,
            )?))
        },
        || {
            if val_idx.is_empty() {
                return Ok(Metrics::default());
            }
            let s0: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start0).collect();
            let s1: Vec<usize> = val_idx.iter().map(|&i| set.pairs[i].start1).collect();
            let labels: Vec<[f32; 2]> = val_idx
                .iter()
                .zip(&val_targets)
                .map(|(&i, t)| {
                    losses::attribute_pseudo_label(&strengths[2 * i], &strengths[2 * i + 1], t)
                })
                .collect();
            let eb = cfg.batch_size.max(1) * 2;
            let a = ens.scores(&set.steps, &index, &s0, Some(&val_targets), eb)?;
            let b = ens.scores(&set.steps, &index, &s1, Some(&val_targets), eb)?;
            Ok(comparative_metrics(&a, &b, &labels, cfg.tie_band))
        },
    )?;
    let model = AttributeModel {
        attributes: set.attributes.clone(),
        zeta,
        reward: ens.freeze()?,
    };
    Ok((
        Model::Attribute(model),
        Task::Attribute,
        train_idx.len(),
        val_idx.len(),
    ))
}

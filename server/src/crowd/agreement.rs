//! Inter-annotator agreement on categorical labels. `counts[u][c]` is how many annotators put
//! unit `u` (a query, or a query's attribute) in category `c`; Cohen's kappa takes two
//! annotators' paired answers.

/// Share of agreeing pairs among all pairs of answers on the same unit.
pub fn percent_agreement(counts: &[Vec<usize>]) -> Option<f64> {
    let (mut agree, mut pairs) = (0usize, 0usize);
    for unit in counts {
        let n: usize = unit.iter().sum();
        if n < 2 {
            continue;
        }
        agree += unit
            .iter()
            .map(|&c| c * c.saturating_sub(1) / 2)
            .sum::<usize>();
        pairs += n * (n - 1) / 2;
    }
    (pairs > 0).then(|| agree as f64 / pairs as f64)
}

/// Cohen's kappa of two annotators' answers on the same units (`a[i]`, `b[i]` categories).
/// `None` with fewer than two units or when chance agreement is total (one category only).
pub fn cohen_kappa(a: &[usize], b: &[usize], categories: usize) -> Option<f64> {
    let n = a.len().min(b.len());
    if n < 2 {
        return None;
    }
    let (mut ma, mut mb) = (vec![0usize; categories], vec![0usize; categories]);
    let mut same = 0usize;
    for (&x, &y) in a.iter().zip(b) {
        if x >= categories || y >= categories {
            return None;
        }
        ma[x] += 1;
        mb[y] += 1;
        same += usize::from(x == y);
    }
    let po = same as f64 / n as f64;
    let pe: f64 = ma
        .iter()
        .zip(&mb)
        .map(|(&x, &y)| (x as f64 / n as f64) * (y as f64 / n as f64))
        .sum();
    (pe < 1.0 - 1e-12).then(|| (po - pe) / (1.0 - pe))
}

/// Fleiss' kappa, in the form that allows a different number of raters per unit (units rated
/// once are left out).
pub fn fleiss_kappa(counts: &[Vec<usize>]) -> Option<f64> {
    let rated: Vec<&Vec<usize>> = counts
        .iter()
        .filter(|u| u.iter().sum::<usize>() >= 2)
        .collect();
    let k = rated.first()?.len();
    let total: usize = rated.iter().map(|u| u.iter().sum::<usize>()).sum();
    let mut p_bar = 0.0;
    let mut share = vec![0.0; k];
    for u in &rated {
        let n: usize = u.iter().sum();
        let same: usize = u.iter().map(|&c| c * c.saturating_sub(1)).sum();
        p_bar += same as f64 / (n * (n - 1)) as f64;
        for (s, &c) in share.iter_mut().zip(u.iter()) {
            *s += c as f64 / total as f64;
        }
    }
    p_bar /= rated.len() as f64;
    let pe: f64 = share.iter().map(|p| p * p).sum();
    (pe < 1.0 - 1e-12).then(|| (p_bar - pe) / (1.0 - pe))
}

/// Krippendorff's alpha for nominal data from the units' category counts (coincidence-matrix
/// form, Krippendorff 2011, "Computing Krippendorff's Alpha-Reliability"; units with one
/// answer are not pairable and drop out).
pub fn krippendorff_alpha(counts: &[Vec<usize>]) -> Option<f64> {
    let k = counts.first()?.len();
    let mut n_c = vec![0.0f64; k];
    let mut disagree = 0.0f64;
    for u in counts {
        let m: usize = u.iter().sum();
        if m < 2 {
            continue;
        }
        let m = m as f64;
        for (c, &x) in u.iter().enumerate() {
            n_c[c] += x as f64;
            for (d, &y) in u.iter().enumerate() {
                if c != d {
                    disagree += (x * y) as f64 / (m - 1.0);
                }
            }
        }
    }
    let n: f64 = n_c.iter().sum();
    let expected: f64 = (0..k)
        .flat_map(|c| (0..k).filter(move |&d| d != c).map(move |d| (c, d)))
        .map(|(c, d)| n_c[c] * n_c[d])
        .sum();
    (n > 1.0 && expected > 0.0).then(|| 1.0 - (n - 1.0) * disagree / expected)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Option<f64>, b: f64, tol: f64) -> bool {
        a.is_some_and(|a| (a - b).abs() < tol)
    }

    #[test]
    fn cohen_matches_the_textbook_example() {
        // 50 items: both yes 20, A yes / B no 5, A no / B yes 10, both no 15 → κ = 0.4.
        let mut a = Vec::new();
        let mut b = Vec::new();
        for (x, y, n) in [(0, 0, 20), (0, 1, 5), (1, 0, 10), (1, 1, 15)] {
            a.extend(std::iter::repeat_n(x, n));
            b.extend(std::iter::repeat_n(y, n));
        }
        assert!(close(cohen_kappa(&a, &b, 2), 0.4, 1e-12));
        assert!(close(cohen_kappa(&a, &a, 2), 1.0, 1e-12));
        assert_eq!(cohen_kappa(&[0, 0], &[0, 0], 2), None, "no variation");
    }

    #[test]
    fn fleiss_matches_the_textbook_example() {
        // Fleiss (1971) as worked on Wikipedia: 10 subjects, 14 raters, 5 categories → 0.210.
        let counts = vec![
            vec![0, 0, 0, 0, 14],
            vec![0, 2, 6, 4, 2],
            vec![0, 0, 3, 5, 6],
            vec![0, 3, 9, 2, 0],
            vec![2, 2, 8, 1, 1],
            vec![7, 7, 0, 0, 0],
            vec![3, 2, 6, 3, 0],
            vec![2, 5, 3, 2, 2],
            vec![6, 5, 2, 1, 0],
            vec![0, 2, 2, 3, 7],
        ];
        assert!(
            close(fleiss_kappa(&counts), 0.210, 5e-4),
            "{:?}",
            fleiss_kappa(&counts)
        );
        assert!(close(
            percent_agreement(&[vec![2, 0], vec![0, 2]]),
            1.0,
            1e-12
        ));
    }

    #[test]
    fn krippendorff_matches_the_published_example() {
        // Krippendorff (2011), nominal data, 4 coders, 12 units (values 1–5; '.' missing):
        // A: 1 2 3 3 2 1 4 1 2 . . .   B: 1 2 3 3 2 2 4 1 2 5 . 3
        // C: . 3 3 3 2 3 4 2 2 5 1 .   D: 1 2 3 3 2 4 4 1 2 5 1 .   → α = 0.743.
        let rows: [[u8; 12]; 4] = [
            [1, 2, 3, 3, 2, 1, 4, 1, 2, 0, 0, 0],
            [1, 2, 3, 3, 2, 2, 4, 1, 2, 5, 0, 3],
            [0, 3, 3, 3, 2, 3, 4, 2, 2, 5, 1, 0],
            [1, 2, 3, 3, 2, 4, 4, 1, 2, 5, 1, 0],
        ];
        let counts: Vec<Vec<usize>> = (0..12)
            .map(|u| {
                let mut c = vec![0; 5];
                for r in &rows {
                    if r[u] > 0 {
                        c[usize::from(r[u]) - 1] += 1;
                    }
                }
                c
            })
            .collect();
        assert!(
            close(krippendorff_alpha(&counts), 0.743, 5e-4),
            "{:?}",
            krippendorff_alpha(&counts)
        );
        assert_eq!(krippendorff_alpha(&[vec![1, 0]]), None, "nothing pairable");
    }
}

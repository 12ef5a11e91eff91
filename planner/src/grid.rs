//! The operating altitudes: the record's gates within `[h_min, h_max]`
//! (METHOD.md section 1), with the reachability rule `|a_s - a_{s-1}| <= r_max * tau`.

use crate::config::{ConfigError, Params};

/// Tolerance (m) on the reachability test, so that a 300 m move is allowed
/// when the limit is exactly 300 m despite rounding.
const REACH_TOL_M: f64 = 1e-6;

/// Operating gates and the moves allowed between them.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Operating altitudes (m), strictly increasing.
    heights_m: Vec<f64>,
    /// Index of each operating gate in the record's gate list.
    record_index: Vec<usize>,
    /// Largest move per interval (m).
    max_move_m: f64,
    /// Lowest and highest reachable gate index from each gate (inclusive).
    reach: Vec<(usize, usize)>,
    /// Index of the start altitude `h_start`.
    start: usize,
    /// Successors of each gate in tie-rule order (METHOD.md section 6).
    order: Vec<Vec<usize>>,
    /// The flat move class of each successor in `order`.
    order_classes: Vec<Vec<usize>>,
    /// Distinct move lengths `|u|` (km) into each gate, ascending.
    classes: Vec<Vec<f64>>,
    /// Offset of each gate's first class in a flat list of all classes.
    class_base: Vec<usize>,
    /// Class of the move `from -> to`, at `to * N + from`; `usize::MAX` if unreachable.
    class_of: Vec<usize>,
}

impl Grid {
    /// Operating altitudes (m), strictly increasing. The grid's fields are
    /// private: the reach sets, tie orders and move classes are derived from
    /// them once, in [`Grid::new`].
    pub fn heights_m(&self) -> &[f64] {
        &self.heights_m
    }

    /// Index of each operating gate in the record's gate list.
    pub fn record_index(&self) -> &[usize] {
        &self.record_index
    }

    /// Largest move per interval (m): `r_max * tau`.
    pub fn max_move_m(&self) -> f64 {
        self.max_move_m
    }

    /// Index of the start gate, nearest to `h_start` (METHOD.md section 1).
    pub fn start(&self) -> usize {
        self.start
    }

    /// Builds the grid from the record's gate heights and the parameters.
    pub fn new(record_heights_m: &[f64], params: &Params) -> Result<Grid, ConfigError> {
        params.validate()?;
        let mut heights_m = Vec::new();
        let mut record_index = Vec::new();
        for (i, &h) in record_heights_m.iter().enumerate() {
            if h >= params.h_min - REACH_TOL_M && h <= params.h_max + REACH_TOL_M {
                heights_m.push(h);
                record_index.push(i);
            }
        }
        if heights_m.len() < 2 {
            return Err(ConfigError::TooFewGates { found: heights_m.len(), h_min: params.h_min, h_max: params.h_max });
        }
        params.check_work(heights_m.len())?;
        let max_move_m = params.max_move_m();
        let n = heights_m.len();
        let reach = (0..n)
            .map(|i| {
                let lo = (0..=i).find(|&j| heights_m[i] - heights_m[j] <= max_move_m + REACH_TOL_M).unwrap_or(i);
                let hi = (i..n).rev().find(|&j| heights_m[j] - heights_m[i] <= max_move_m + REACH_TOL_M).unwrap_or(i);
                (lo, hi)
            })
            .collect();
        let start = match params.h_start {
            None => 0,
            Some(h) => nearest(&heights_m, h),
        };
        let mut grid = Grid {
            heights_m,
            record_index,
            max_move_m,
            reach,
            start,
            order: Vec::new(),
            order_classes: Vec::new(),
            classes: Vec::new(),
            class_base: Vec::new(),
            class_of: vec![usize::MAX; n * n],
        };
        grid.order = (0..n).map(|i| grid.candidates(i)).collect();
        let mut base = 0;
        for to in 0..n {
            let mut lens: Vec<f64> = grid.reach(to).map(|from| grid.move_km(from, to).abs()).collect();
            lens.sort_by(f64::total_cmp);
            lens.dedup();
            for from in grid.reach(to) {
                let u = grid.move_km(from, to).abs();
                grid.class_of[to * n + from] = lens.iter().position(|&l| l == u).expect("class of a reachable move");
            }
            grid.class_base.push(base);
            base += lens.len();
            grid.classes.push(lens);
        }
        grid.order_classes = (0..n)
            .map(|from| {
                grid.order[from]
                    .iter()
                    .map(|&to| grid.flat_class(from, to).expect("a successor is reachable"))
                    .collect()
            })
            .collect();
        Ok(grid)
    }

    /// Successors of `from` in tie-rule order (precomputed [`Grid::candidates`]).
    #[inline]
    pub fn order(&self, from: usize) -> &[usize] {
        &self.order[from]
    }

    /// The flat move class ([`Grid::flat_class`]) of each successor of
    /// `from` in [`Grid::order`].
    #[inline]
    pub fn order_classes(&self, from: usize) -> &[usize] {
        &self.order_classes[from]
    }

    /// Distinct move lengths `|u|` (km) that reach gate `to`, ascending.
    #[inline]
    pub fn move_classes(&self, to: usize) -> &[f64] {
        &self.classes[to]
    }

    /// Index of the class of move `from -> to` in a flat list of every
    /// gate's classes (see [`Grid::class_count`]); `None` if unreachable.
    #[inline]
    pub fn flat_class(&self, from: usize, to: usize) -> Option<usize> {
        let c = self.class_of[to * self.len() + from];
        (c != usize::MAX).then(|| self.class_base[to] + c)
    }

    /// Offset of gate `to`'s first move class in the flat list of classes.
    #[inline]
    pub fn flat_class_base(&self, to: usize) -> usize {
        self.class_base[to]
    }

    /// Total number of move classes over all destination gates.
    pub fn class_count(&self) -> usize {
        self.classes.iter().map(Vec::len).sum()
    }

    /// Whether `to` is reachable from `from` in one interval.
    #[inline]
    pub fn reachable(&self, from: usize, to: usize) -> bool {
        self.reach(from).contains(&to)
    }

    /// Number of operating gates `N`.
    pub fn len(&self) -> usize {
        self.heights_m.len()
    }

    /// Always false: a grid has at least two gates.
    pub fn is_empty(&self) -> bool {
        self.heights_m.is_empty()
    }

    /// Gates reachable in one interval from gate `i` (inclusive range).
    #[inline]
    pub fn reach(&self, i: usize) -> std::ops::RangeInclusive<usize> {
        let (lo, hi) = self.reach[i];
        lo..=hi
    }

    /// The gates that paths from any gate between the lowest and the
    /// highest of `starts` can fly at leads `1..=leads`, into `out` (lead
    /// `s`'s at `out[s - 1]`): lead 1's are the gates one interval from
    /// those, each later lead's those one interval from the last lead's. A gate's reach is an interval that
    /// holds it and moves up with it, so each lead's gates form one
    /// interval: the destinations `to` of moves from the lead's origins
    /// `[lo, hi]` are exactly those whose reach meets `[lo, hi]`.
    pub fn reached(&self, starts: &[usize], leads: usize, out: &mut Vec<std::ops::RangeInclusive<usize>>) {
        out.clear();
        let (Some(&lo), Some(&hi)) = (starts.iter().min(), starts.iter().max()) else { return };
        out.extend(self.origins(lo, hi, leads + 1).skip(1).map(|(_, lo, hi)| lo..=hi));
    }

    /// The origins of each lead's moves on paths from any gate of
    /// `lo..=hi`: `(s, lo_s, hi_s)` for `s = 1..=leads`, lead 1's being
    /// `lo..=hi` itself and each later lead's the gates one interval from
    /// the last lead's (one interval, as in [`Grid::reached`]).
    pub fn origins(&self, lo: usize, hi: usize, leads: usize) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        (1..=leads).scan((lo, hi), move |span, s| {
            if s > 1 {
                *span = (*self.reach(span.0).start(), *self.reach(span.1).end());
            }
            Some((s, span.0, span.1))
        })
    }

    /// Move from gate `from` to gate `to`, in km.
    #[inline]
    pub fn move_km(&self, from: usize, to: usize) -> f64 {
        (self.heights_m[to] - self.heights_m[from]) / 1000.0
    }

    /// Candidate successors of `from` in the tie-rule order of METHOD.md
    /// section 6: by `|move|` ascending, then lower altitude first.
    pub fn candidates(&self, from: usize) -> Vec<usize> {
        let mut c: Vec<usize> = self.reach(from).collect();
        c.sort_by(|&a, &b| {
            let da = (self.heights_m[a] - self.heights_m[from]).abs();
            let db = (self.heights_m[b] - self.heights_m[from]).abs();
            da.total_cmp(&db).then(self.heights_m[a].total_cmp(&self.heights_m[b]))
        });
        c
    }
}

/// Index of the gate nearest to `h` (ties: the lower gate).
pub fn nearest(heights_m: &[f64], h: f64) -> usize {
    let mut best = 0;
    for (i, &g) in heights_m.iter().enumerate() {
        if (g - h).abs() < (heights_m[best] - h).abs() {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn default_heights() -> Vec<f64> {
        (0..=20).map(|i| 100.0 + 50.0 * i as f64).collect()
    }

    #[test]
    fn default_grid_has_18_gates_and_six_gate_moves() {
        let g = Grid::new(&default_heights(), &Params::default()).unwrap();
        assert_eq!(g.len(), 18);
        assert_eq!(g.heights_m[0], 150.0);
        assert_eq!(g.heights_m[17], 1000.0);
        assert_eq!(g.reach(0), 0..=6);
        assert_eq!(g.reach(10), 4..=16);
        assert_eq!(g.start, 0);
        assert_eq!(&g.candidates(10)[..5], &[10, 9, 11, 8, 12]);
        assert_eq!(g.order(10), g.candidates(10).as_slice());
        assert_eq!(g.move_classes(10).len(), 7);
        assert_eq!(g.move_classes(0).len(), 7);
        assert_eq!(g.flat_class(9, 10), g.flat_class(11, 10));
        assert_eq!(g.flat_class(0, 10), None);
        assert!(g.reachable(0, 6) && !g.reachable(0, 7));
    }

    #[test]
    fn reached_gates_are_the_destinations_of_paths_from_the_starts() {
        // Even and uneven gates, moves of one to six gates, gates too far
        // apart to move between.
        let uneven: Vec<f64> = (0..15).map(|i| 150.0 + 40.0 * i as f64 + 9.0 * (i * i % 7) as f64).collect();
        let wide = [150.0, 200.0, 900.0, 950.0, 1000.0];
        for (heights, r_max) in
            [(default_heights(), 0.01), (uneven, 0.004), (default_heights(), 0.002), (wide.to_vec(), 0.01)]
        {
            let g = Grid::new(&heights, &Params { r_max, ..Params::default() }).unwrap();
            let mut reached = Vec::new();
            for starts in [vec![0], vec![g.len() - 1], vec![3, 4], vec![1, g.len() - 2, 2]] {
                g.reached(&starts, 4, &mut reached);
                assert_eq!(reached.len(), 4);
                // Brute force: the gates that s moves from a gate between
                // the lowest and the highest start end at (the origins a
                // plane is filled for).
                let (lo, hi) = (*starts.iter().min().unwrap(), *starts.iter().max().unwrap());
                let mut at: Vec<bool> = (0..g.len()).map(|i| (lo..=hi).contains(&i)).collect();
                for lead in &reached {
                    at = (0..g.len()).map(|to| (0..g.len()).any(|from| at[from] && g.reachable(from, to))).collect();
                    let want: Vec<usize> = (0..g.len()).filter(|&i| at[i]).collect();
                    assert_eq!(lead.clone().collect::<Vec<_>>(), want, "{heights:?} {starts:?}");
                }
                // Each lead's origins: the starts' span, then the gates
                // reached before it (checked just above by brute force).
                let origins: Vec<_> = g.origins(lo, hi, 5).collect();
                assert_eq!(origins[0], (1, lo, hi));
                for (s, lead) in reached.iter().enumerate() {
                    assert_eq!(origins[s + 1], (s + 2, *lead.start(), *lead.end()), "{heights:?} {starts:?}");
                }
            }
        }
    }

    #[test]
    fn uneven_gates_and_start_not_on_a_gate() {
        let h = [120.0, 160.0, 217.0, 274.0, 331.0, 388.0, 445.0, 502.0];
        let p = Params { h_min: 150.0, h_max: 500.0, ..Params::default() };
        let g = Grid::new(&h, &p).unwrap();
        assert_eq!(g.heights_m[0], 160.0);
        assert_eq!(g.record_index[0], 1);
        assert_eq!(g.start, 0);
        assert_eq!(g.reach(0), 0..=5);
    }

    #[test]
    fn too_few_gates() {
        let e = Grid::new(&[100.0, 200.0], &Params::default()).unwrap_err();
        assert!(matches!(e, ConfigError::TooFewGates { found: 1, .. }));
    }
}

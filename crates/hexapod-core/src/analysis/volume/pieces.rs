//! The volume's connected pieces, from a grid of cells joined where the
//! segment between them is clear.

use nalgebra::Vector3;

use super::bounds::bounds;
use super::line::{line_axis, line_intervals, Line};
use crate::analysis::{home_sign, limit_at};
use crate::data::Data;
use crate::model::Model;
use crate::pose::Pose;

/// The pieces of the constant-orientation workspace: the feasible
/// intervals of a grid of lines across its box, joined where intervals of
/// neighbouring lines overlap, and which piece holds a given position.
/// Along each line the pieces are told apart exactly; across, to the grid's
/// spacing.
#[derive(Debug, Clone)]
pub struct Pieces {
    axis: usize,
    grid: usize,
    origin: (f64, f64),
    spacing: (f64, f64),
    /// Per line (row-major over the two axes across), its intervals and their labels.
    lines: Vec<Vec<(f64, f64, usize)>>,
    /// The label of the piece holding the position asked for.
    pub home: Option<usize>,
    /// How many pieces there are (each at least a thousandth of the whole).
    pub count: usize,
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// The pieces on `grid`² lines, with the one holding `position` as home's.
pub fn pieces(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    position: &Vector3<f64>,
    grid: usize,
) -> Pieces {
    let b = bounds(model, rotation);
    let sign = home_sign(model, data);
    let axis = line_axis(model);
    let (i, j) = Line::across(axis);
    let grid = grid.max(2);
    let spacing = (
        (b.max[i] - b.min[i]) / (grid - 1) as f64,
        (b.max[j] - b.min[j]) / (grid - 1) as f64,
    );
    let origin = (b.min[i], b.min[j]);
    let line_of = |k: usize| {
        Line::along(
            axis,
            origin.0 + (k / grid) as f64 * spacing.0,
            origin.1 + (k % grid) as f64 * spacing.1,
        )
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // every row of lines on the next free thread (each with its own scratch)
    let rows = |work: &(dyn Fn(&mut Data, usize) + Sync)| {
        let next_row = std::sync::atomic::AtomicUsize::new(0);
        std::thread::scope(|s| {
            for _ in 0..threads {
                s.spawn(|| {
                    let mut data = model.make_data();
                    loop {
                        let a = next_row.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if a >= grid {
                            break;
                        }
                        work(&mut data, a);
                    }
                });
            }
        });
    };
    // per row of lines, each line's feasible intervals
    type Row = Vec<Vec<(f64, f64)>>;
    let found: Vec<std::sync::Mutex<Row>> = (0..grid)
        .map(|_| std::sync::Mutex::new(Vec::new()))
        .collect();
    rows(&|data, a| {
        let (mut points, mut intervals) = (Vec::with_capacity(64), Vec::with_capacity(16));
        let row: Vec<Vec<(f64, f64)>> = (0..grid)
            .map(|c| {
                line_intervals(
                    model,
                    data,
                    rotation,
                    &line_of(a * grid + c),
                    (b.min[axis], b.max[axis]),
                    sign,
                    &mut points,
                    &mut intervals,
                );
                intervals.clone()
            })
            .collect();
        *found[a].lock().expect("no thread panics holding it") = row;
    });
    let mut lines = Vec::with_capacity(grid * grid);
    let mut next = 0;
    for row in found {
        for line in row.into_inner().expect("no thread panicked") {
            lines.push(
                line.into_iter()
                    .map(|(s, e)| {
                        next += 1;
                        (s, e, next - 1)
                    })
                    .collect::<Vec<_>>(),
            );
        }
    }
    // the joins between neighbouring lines, row by row on every thread
    let joins: Vec<std::sync::Mutex<Vec<(usize, usize)>>> = (0..grid)
        .map(|_| std::sync::Mutex::new(Vec::new()))
        .collect();
    rows(&|data, a| {
        let mut row = Vec::new();
        for c in 0..grid {
            let here = a * grid + c;
            for there in [
                (a + 1 < grid).then(|| here + grid),
                (c + 1 < grid).then(|| here + 1),
            ]
            .into_iter()
            .flatten()
            {
                for x in &lines[here] {
                    for y in &lines[there] {
                        // overlapping intervals of neighbouring lines join
                        // where the segment between them, across the lines
                        // at the overlap's middle, stays feasible and clear
                        // of a singularity the determinant only touches
                        if !(x.0 < y.1 && y.0 < x.1) {
                            continue;
                        }
                        let t = 0.5 * (x.0.max(y.0) + x.1.min(y.1));
                        if clear_between(
                            model,
                            data,
                            rotation,
                            &line_of(here).at(t),
                            &line_of(there).at(t),
                            sign,
                        ) {
                            row.push((x.2, y.2));
                        }
                    }
                }
            }
        }
        *joins[a].lock().expect("no thread panics holding it") = row;
    });
    let mut parent: Vec<usize> = (0..next).collect();
    for row in joins {
        for (x, y) in row.into_inner().expect("no thread panicked") {
            let (rx, ry) = (find(&mut parent, x), find(&mut parent, y));
            parent[rx] = ry;
        }
    }
    let roots: Vec<usize> = (0..next).map(|k| find(&mut parent, k)).collect();
    let mut length = vec![0.0; next];
    for line in lines.iter_mut() {
        for iv in line.iter_mut() {
            iv.2 = roots[iv.2];
            length[iv.2] += iv.1 - iv.0;
        }
    }
    // slivers at the edge that the straight joins miss are not pieces: a
    // piece holds at least a thousandth of the whole
    let total: f64 = length.iter().sum();
    let count = length.iter().filter(|l| **l > 1e-3 * total).count();
    // home's: the interval nearest the position on the nearest line
    let a = (((position[i] - origin.0) / spacing.0).round().max(0.0) as usize).min(grid - 1);
    let c = (((position[j] - origin.1) / spacing.1).round().max(0.0) as usize).min(grid - 1);
    let t = position[axis];
    let home = lines[a * grid + c]
        .iter()
        .min_by(|x, y| {
            let d = |iv: &(f64, f64, usize)| (iv.0 - t).max(t - iv.1).max(0.0);
            d(x).total_cmp(&d(y))
        })
        .map(|iv| iv.2);
    Pieces {
        axis,
        grid,
        origin,
        spacing,
        lines,
        home,
        count,
    }
}

impl Pieces {
    /// Whether the interval `(s, e)` of the line at `(u, v)` belongs to
    /// home's piece: an interval of home's on one of the 2×2 grid lines
    /// about it overlaps it (4×4 where none of those holds anything there).
    pub fn is_home(&self, u: f64, v: f64, (s, e): (f64, f64)) -> bool {
        let Some(home) = self.home else {
            return false;
        };
        let fu = (u - self.origin.0) / self.spacing.0;
        let fv = (v - self.origin.1) / self.spacing.1;
        for reach in [0_isize, 1] {
            let mut any = false;
            for a in fu.floor() as isize - reach..=fu.ceil() as isize + reach {
                for c in fv.floor() as isize - reach..=fv.ceil() as isize + reach {
                    if a < 0 || c < 0 || a >= self.grid as isize || c >= self.grid as isize {
                        continue;
                    }
                    for iv in &self.lines[a as usize * self.grid + c as usize] {
                        if iv.0 < e && s < iv.1 {
                            if iv.2 == home {
                                return true;
                            }
                            any = true;
                        }
                    }
                }
            }
            if any {
                return false;
            }
        }
        false
    }

    /// The axis the lines run along.
    pub fn axis(&self) -> usize {
        self.axis
    }
}

/// Points checked between two neighbouring lines' intervals before they
/// are joined into one piece.
const JOIN_SAMPLES: usize = 16;

/// Whether the straight way from `p` to `q` (both feasible) is feasible:
/// [`JOIN_SAMPLES`] points on it pass `limit_at`, and where the relative
/// determinant dips between them (a smaller sample inside than at both
/// ends), its minimum, found by golden section, is not a singularity.
fn clear_between(
    model: &Model,
    data: &mut Data,
    rotation: &nalgebra::UnitQuaternion<f64>,
    p: &Vector3<f64>,
    q: &Vector3<f64>,
    sign: f64,
) -> bool {
    let pose = |f: f64| Pose {
        position_m: p + (q - p) * f,
        rotation: *rotation,
    };
    let det = |data: &mut Data, f: f64| -> f64 {
        match crate::kinematics::inverse_position(model, data, &pose(f)) {
            Ok(_) => (crate::analysis::relative_determinant(model, data) * sign).abs(),
            Err(_) => 0.0,
        }
    };
    let mut samples = [0.0; JOIN_SAMPLES + 1];
    for (k, s) in samples.iter_mut().enumerate() {
        let f = k as f64 / JOIN_SAMPLES as f64;
        if k > 0 && k < JOIN_SAMPLES && limit_at(model, data, &pose(f), sign).is_some() {
            return false;
        }
        *s = det(data, f);
    }
    let (k, low) =
        samples.iter().enumerate().fold(
            (0, f64::INFINITY),
            |(bk, b), (k, &v)| if v < b { (k, v) } else { (bk, b) },
        );
    if k == 0 || k == JOIN_SAMPLES || low > 0.5 * samples[0].min(samples[JOIN_SAMPLES]) {
        return true;
    }
    // a dip: its bottom
    let h = 1.0 / JOIN_SAMPLES as f64;
    let (_, bottom) = crate::analysis::golden_min(
        |f| det(data, f),
        |v| *v,
        ((k as f64 - 1.0) * h, (k as f64 + 1.0) * h),
        80,
    );
    bottom >= crate::analysis::SINGULAR_RELATIVE_DETERMINANT
}

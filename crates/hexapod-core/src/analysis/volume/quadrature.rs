//! The two outer integrals: adaptive Simpson quadratures of the lines'
//! lengths, on one thread or several.

use super::bounds::Bounds;

/// Panels every Simpson quadrature starts from: fine enough that no part of
/// the set falls between the first samples (the workspace need not reach the
/// box's centre).
const PANELS: usize = 24;

/// Which of the [`PANELS`] a quadrature takes: all in order, or the next
/// one a shared counter hands out (threads sharing one quadrature).
#[derive(Debug, Clone, Copy)]
enum Panels<'a> {
    All,
    Shared(&'a std::sync::atomic::AtomicUsize),
}

/// Adaptive Simpson of `f` over the panels `panels` of `[a, b]` cut in
/// [`PANELS`], to absolute tolerance `tol` over the whole (at most `depth`
/// halvings).
fn simpson(
    f: &mut dyn FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
    depth: u32,
    panels: Panels,
) -> f64 {
    let h = (b - a) / PANELS as f64;
    let mut total = 0.0;
    let mut last: Option<(usize, f64)> = None;
    loop {
        let k = match panels {
            Panels::All => last.map_or(0, |(k, _)| k + 1),
            Panels::Shared(next) => next.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        };
        if k >= PANELS {
            return total;
        }
        let (x0, x1) = (a + k as f64 * h, a + (k + 1) as f64 * h);
        // the panel before's right end, when it was this thread's
        let fa = match last {
            Some((j, fb)) if j + 1 == k => fb,
            _ => f(x0),
        };
        let (fm, fb) = (f(0.5 * (x0 + x1)), f(x1));
        let whole = h / 6.0 * (fa + 4.0 * fm + fb);
        total += step(f, x0, x1, fa, fm, fb, whole, tol / PANELS as f64, depth);
        last = Some((k, fb));
    }
}

#[allow(clippy::too_many_arguments)]
fn step(
    f: &mut dyn FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (f(0.5 * (a + m)), f(0.5 * (m + b)));
    let left = (m - a) / 6.0 * (fa + 4.0 * lm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * rm + fb);
    let diff = left + right - whole;
    if depth == 0 || diff.abs() <= 15.0 * tol {
        return left + right + diff / 15.0;
    }
    step(f, a, m, fa, lm, fm, left, tol / 2.0, depth - 1)
        + step(f, m, b, fm, rm, fb, right, tol / 2.0, depth - 1)
}

/// One pass of the double quadrature over the outer panels `panels`, to
/// `tol_of` of the box's volume.
fn pass(length: &mut dyn FnMut(f64, f64) -> f64, b: &Bounds, tol_of: f64, panels: Panels) -> f64 {
    let w = b.max - b.min;
    let mut area = |z: f64| {
        let mut line = |x: f64| length(x, z);
        simpson(
            &mut line,
            b.min.x,
            b.max.x,
            tol_of * w.x * w.y,
            10,
            Panels::All,
        )
    };
    simpson(
        &mut area,
        b.min.z,
        b.max.z,
        tol_of * w.product(),
        10,
        panels,
    )
}

/// The integral of a line length `length(x, z)` over the box's x and z
/// (the lines along its y): a volume [m³], to about `relative` of itself.
pub fn integrate(length: &mut dyn FnMut(f64, f64) -> f64, b: &Bounds, relative: f64) -> f64 {
    // a first coarse pass sets the absolute tolerance of the fine one
    let rough = pass(length, b, 1e-3, Panels::All);
    if rough <= 0.0 {
        return 0.0;
    }
    pass(
        length,
        b,
        relative * rough / (b.max - b.min).product(),
        Panels::All,
    )
}

/// [`integrate`] on `threads` threads, each with the line length `make`
/// gives it (its own scratch), each taking the next outer panel left (the
/// workspace fills the box unevenly): the same quadrature, so the same
/// result but for the order of the sum.
pub fn integrate_parallel<F, L>(make: &F, b: &Bounds, relative: f64, threads: usize) -> f64
where
    F: Fn() -> L + Sync,
    L: FnMut(f64, f64) -> f64,
{
    let threads = threads.clamp(1, PANELS);
    let run = |tol_of: f64| -> f64 {
        let next = std::sync::atomic::AtomicUsize::new(0);
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads)
                .map(|_| {
                    let next = &next;
                    s.spawn(move || {
                        let mut length = make();
                        pass(&mut length, b, tol_of, Panels::Shared(next))
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a quadrature thread does not panic"))
                .sum()
        })
    };
    let rough = run(1e-3);
    if rough <= 0.0 {
        return 0.0;
    }
    run(relative * rough / (b.max - b.min).product())
}

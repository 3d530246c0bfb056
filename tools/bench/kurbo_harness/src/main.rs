//! Reads one offset job per line from stdin: `d tol x0 y0 x1 y1 x2 y2 x3 y3`,
//! offsets the cubic with kurbo 0.13's `offset::offset_cubic`, and prints, per
//! job, the time per offset in seconds (best of several repetitions) and the
//! resulting cubics: `time n x0 y0 x1 y1 x2 y2 x3 y3 ...` (n cubics, lines and
//! quadratics elevated).  `d` follows kerf's convention (normal to the right
//! of travel); kurbo offsets to the left (`turn_90`), so it is given -d.
use std::io::{self, BufRead, Write};
use std::time::Instant;

use kurbo::offset::offset_cubic;
use kurbo::{BezPath, CubicBez, PathEl, Point};

fn offset(c: CubicBez, d: f64, tol: f64) -> BezPath {
    let mut path = BezPath::new();
    offset_cubic(c, -d, tol, &mut path);
    path
}

fn main() {
    let stdin = io::stdin();
    let stdout = io::stdout();
    let mut out = stdout.lock();
    for line in stdin.lock().lines() {
        let line = line.expect("read");
        let v: Vec<f64> = line.split_whitespace().map(|s| s.parse().expect("number")).collect();
        if v.len() != 10 {
            continue;
        }
        let (d, tol) = (v[0], v[1]);
        let c = CubicBez::new(
            Point::new(v[2], v[3]),
            Point::new(v[4], v[5]),
            Point::new(v[6], v[7]),
            Point::new(v[8], v[9]),
        );
        let mut path = offset(c, d, tol);
        // repetitions: enough to take at least ~20 ms, best of three rounds
        let mut reps = 1usize;
        let mut best = f64::INFINITY;
        loop {
            let t0 = Instant::now();
            for _ in 0..reps {
                path = offset(c, d, tol);
            }
            let el = t0.elapsed().as_secs_f64();
            if el > 0.02 || reps > 1 << 16 {
                best = best.min(el / reps as f64);
                if best.is_finite() && reps > 1 {
                    break;
                }
            }
            reps *= 2;
        }
        for _ in 0..2 {
            let t0 = Instant::now();
            for _ in 0..reps {
                path = offset(c, d, tol);
            }
            best = best.min(t0.elapsed().as_secs_f64() / reps as f64);
        }
        let mut cubics: Vec<[f64; 8]> = Vec::new();
        let mut cur = Point::ZERO;
        for el in path.elements() {
            match *el {
                PathEl::MoveTo(p) => cur = p,
                PathEl::LineTo(p) => {
                    let a = cur.lerp(p, 1.0 / 3.0);
                    let b = cur.lerp(p, 2.0 / 3.0);
                    cubics.push([cur.x, cur.y, a.x, a.y, b.x, b.y, p.x, p.y]);
                    cur = p;
                }
                PathEl::QuadTo(q, p) => {
                    let a = cur + (q - cur) * (2.0 / 3.0);
                    let b = p + (q - p) * (2.0 / 3.0);
                    cubics.push([cur.x, cur.y, a.x, a.y, b.x, b.y, p.x, p.y]);
                    cur = p;
                }
                PathEl::CurveTo(a, b, p) => {
                    cubics.push([cur.x, cur.y, a.x, a.y, b.x, b.y, p.x, p.y]);
                    cur = p;
                }
                PathEl::ClosePath => {}
            }
        }
        write!(out, "{:e} {}", best, cubics.len()).unwrap();
        for c in &cubics {
            for x in c {
                write!(out, " {:e}", x).unwrap();
            }
        }
        writeln!(out).unwrap();
    }
}

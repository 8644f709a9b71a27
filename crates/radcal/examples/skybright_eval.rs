//! Evaluate `skybr` from the real skybright.cal for directions read from
//! standard input (`dx dy dz` per line), one value per line, as
//! `rcalc -f rayinit.cal -f skybright.cal -e ...` does, so the two can be
//! timed on the same input (scripts/bench/radcal.sh). With `--eval-only N`
//! it times N evaluations without text I/O and prints ns per evaluation.
//! `EXPR=gamma` evaluates another expression of the file; `NOARGS=1`
//! compiles without folding the real arguments in (as a generic program).

use std::io::{BufRead, BufWriter, Write};

use radcal::{RayEnv, Scratch, Session};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path: Vec<std::path::PathBuf> = std::env::var("RAYPATH")
        .unwrap_or_else(|_| ".".into())
        .split(':')
        .map(Into::into)
        .collect();
    let mut s = Session::new(path)?;
    let ctx = s.use_file("skybright.cal")?;
    let origin = radcal::Loc {
        file: "bench".into(),
        line: 1,
        col: 1,
    };
    let expr = std::env::var("EXPR").unwrap_or_else(|_| "skybr".into());
    let e = s.parse_expr(&expr, &ctx, &origin)?;
    let (prog, _) = if std::env::var("NOARGS").is_ok() {
        s.compile(&[e])?
    } else {
        s.compile_for_args(
            &[e],
            &[1.0, 14.06, 25.74, 0.8441, 0.373648, 0.380788, 0.845806],
        )?
    };
    let mut env = RayEnv {
        args: vec![1.0, 14.06, 25.74, 0.8441, 0.373648, 0.380788, 0.845806],
        ..Default::default()
    };
    let mut scratch = Scratch::new();
    let args: Vec<String> = std::env::args().collect();
    if args.len() == 3 && args[1] == "--eval-only" {
        let n: usize = args[2].parse()?;
        let t = std::time::Instant::now();
        let mut sum = 0.0;
        for i in 0..n {
            let a = i as f64 * 1e-4;
            let z = 0.05 + 0.9 * ((i * 7919) % 1000) as f64 / 1000.0;
            let r = (1.0 - z * z).sqrt();
            env.chan[0] = r * a.cos();
            env.chan[1] = r * a.sin();
            env.chan[2] = z;
            sum += prog.evaluator(&env, &mut scratch).eval(0)?;
        }
        let dt = t.elapsed().as_secs_f64();
        println!(
            "{n} evaluations in {dt:.3} s: {:.1} ns each (checksum {sum:.6e})",
            dt * 1e9 / n as f64
        );
        return Ok(());
    }
    let stdin = std::io::stdin();
    let mut out = BufWriter::new(std::io::stdout().lock());
    for line in stdin.lock().lines() {
        let line = line?;
        let v: Vec<f64> = line
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()?;
        if v.len() < 3 {
            continue;
        }
        env.chan[0..3].copy_from_slice(&v[0..3]);
        let x = prog.evaluator(&env, &mut scratch).eval(0)?;
        writeln!(out, "{x}")?;
    }
    out.flush()?;
    Ok(())
}

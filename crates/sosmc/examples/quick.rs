fn main() {
    let sc = sosmc::Scenario::default();
    let mut v = Vec::new();
    for _ in 0..30 {
        let t = std::time::Instant::now();
        let r = sosmc::run(&sc).unwrap();
        std::hint::black_box(&r);
        v.push(t.elapsed().as_secs_f64() * 1e3);
    }
    v.sort_by(f64::total_cmp);
    println!("median {:.3} ms min {:.3}", v[15], v[0]);
}

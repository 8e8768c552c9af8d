fn main() {
    let r = sosmc::run(&sosmc::Scenario::default()).unwrap();
    println!("{}", r.metrics.rmse.x);
}

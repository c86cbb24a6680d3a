//! Compile-fail tests of the model DSL: every error is reported with a span on the offending
//! token and a message that says what was expected (the `.stderr` files are the reference).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
    t.pass("tests/pass/*.rs");
}

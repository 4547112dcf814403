//! Reading a case: parse, validate and derive, the fixed cost in front of
//! every analysis (and of every point of a parameter sweep).

// The allocator of the `liftprop` binary and of the Python module, so that
// the figures are theirs.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use liftprop::case::{Case, Document, EXAMPLE_TOML, Format, Override};

fn bench(c: &mut Criterion) {
    let doc = Document::parse(EXAMPLE_TOML, Format::Toml, "x").unwrap();
    let json = Format::Json.write(doc.table()).unwrap();
    let yaml = Format::Yaml.write(doc.table()).unwrap();
    let dir = Path::new(".");
    c.bench_function("case/read example (toml)", |b| {
        b.iter(|| Case::from_text(black_box(EXAMPLE_TOML), Format::Toml, "x", dir, &[]).unwrap())
    });
    c.bench_function("case/read example (json)", |b| {
        b.iter(|| Case::from_text(black_box(&json), Format::Json, "x", dir, &[]).unwrap())
    });
    c.bench_function("case/read example (yaml)", |b| {
        b.iter(|| Case::from_text(black_box(&yaml), Format::Yaml, "x", dir, &[]).unwrap())
    });
    let sets = [
        Override::parse("operating.v_inf=25").unwrap(),
        Override::parse("blade.chord[3]=0.09").unwrap(),
    ];
    c.bench_function("case/read example + 2 overrides", |b| {
        b.iter(|| Case::from_text(EXAMPLE_TOML, Format::Toml, "x", dir, black_box(&sets)).unwrap())
    });
    let case = Case::example(&[]).unwrap();
    c.bench_function("case/derived quantities", |b| {
        b.iter(|| black_box(&case).derived())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);

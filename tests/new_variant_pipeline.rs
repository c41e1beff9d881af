//! A variant list goes through the whole toolchain with no hand-written
//! code: derive it with sympy into a temporary place, load and validate the
//! output with croc-codegen, and emit the kernel module (type, trait
//! implementation, `VariantId` entry) that croc-macros would expand.

#[test]
fn a_variant_list_becomes_kernel_code() {
    let dir = tempfile::tempdir().unwrap();
    let list = dir.path().join("variants.toml");
    std::fs::write(
        &list,
        "[[variant]]\nconstraints = [\"init_pos\", \"init_vel\", \"end_vel\", \"end_pos\"]\n",
    )
    .unwrap();
    let out = croc_codegen::python::derivation_command(&[
        "--variants",
        list.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ])
    .unwrap_or_else(|e| panic!("{e}"))
    .output()
    .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let text = std::fs::read_to_string(dir.path().join("curves.json")).unwrap();
    let derivation = croc_codegen::load(&text).unwrap();
    assert_eq!(derivation.variants.len(), 1);
    let v = &derivation.variants[0];
    assert_eq!(
        (v.name.as_str(), v.degree, v.free_index),
        ("c0_dc0_dc1_c1", 4, 2)
    );

    let selected: Vec<_> = derivation.variants.iter().collect();
    let module = croc_codegen::emit::variants_module(&derivation, &selected);
    let code = croc_codegen::emit::pretty(&module).unwrap();
    for needle in [
        "pub struct C0Dc0Dc1C1;",
        "impl ::croc_kernel::CurveVariant for C0Dc0Dc1C1",
        "pub const ALL: [VariantId; 1] = [VariantId::C0Dc0Dc1C1];",
        "fn wrench_points<F: ::croc_kernel::Real>",
        "pub const MAX_WRENCH_DEGREE: usize = 5",
    ] {
        assert!(code.contains(needle), "missing `{needle}`");
    }
    // The same variant in the committed output emits the same code.
    let committed =
        croc_codegen::load(&std::fs::read_to_string(croc_codegen::python::curves_path()).unwrap())
            .unwrap();
    let same = committed.variant("c0_dc0_dc1_c1").unwrap();
    assert_eq!(
        croc_codegen::emit::variant_type(v).to_string(),
        croc_codegen::emit::variant_type(same).to_string()
    );
}

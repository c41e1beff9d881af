//! `curve_variants!`: expands the committed sympy derivation output into the
//! kernel's variant types. A thin shell over `croc-codegen`, which holds the
//! model, the validation and the emission.
//!
//! ```text
//! croc_macros::curve_variants!(path = "curves.json");
//! croc_macros::curve_variants!(path = "curves.json", variants = [c0_dc0_c1]);
//! ```
//!
//! `path` is relative to the invoking crate's own directory (its
//! `CARGO_MANIFEST_DIR`), nowhere else: the file must be part of the crate,
//! so that `cargo package` and vendoring carry it, and no stray file
//! higher up can be picked instead. Cargo rebuilds the invoking crate
//! whenever that file changes.

use std::path::PathBuf;

use proc_macro2::{Span, TokenStream};
use quote::quote;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{bracketed, Ident, LitStr, Token};

/// Expands every variant of the derivation output (or those listed in
/// `variants = [..]`) into `CurveVariant` types and the `VariantId` enum.
#[proc_macro]
pub fn curve_variants(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    match syn::parse::<Args>(input).and_then(expand) {
        Ok(tokens) => tokens.into(),
        Err(err) => err.to_compile_error().into(),
    }
}

/// Expands into the kernel's `Constraint` enum, emitted from croc-codegen's
/// model (the one list of constraints: names, symbols, order). Takes no
/// arguments.
#[proc_macro]
pub fn constraint_type(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    if !input.is_empty() {
        let message = "`constraint_type!` takes no arguments";
        return syn::Error::new(Span::call_site(), message)
            .to_compile_error()
            .into();
    }
    croc_codegen::emit::constraint_type().into()
}

struct Args {
    path: LitStr,
    variants: Option<Vec<Ident>>,
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut path = None;
        let mut variants = None;
        while !input.is_empty() {
            let key: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            match key.to_string().as_str() {
                "path" if path.is_none() => path = Some(input.parse()?),
                "variants" if variants.is_none() => {
                    let content;
                    bracketed!(content in input);
                    let list = Punctuated::<Ident, Token![,]>::parse_terminated(&content)?;
                    variants = Some(list.into_iter().collect());
                }
                "path" | "variants" => {
                    return Err(syn::Error::new(key.span(), format!("`{key}` given twice")))
                }
                _ => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!("unknown argument `{key}`: expected `path` or `variants`"),
                    ))
                }
            }
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        let path = path.ok_or_else(|| {
            syn::Error::new(
                Span::call_site(),
                "missing `path = \"curves.json\"` (relative to the crate's directory)",
            )
        })?;
        Ok(Args { path, variants })
    }
}

/// `relative` in the invoking crate's directory.
fn resolve(relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR")?).join(relative);
    path.is_file().then_some(path)
}

fn expand(args: Args) -> syn::Result<TokenStream> {
    let lit = &args.path;
    let path = resolve(&lit.value()).ok_or_else(|| {
        syn::Error::new(
            lit.span(),
            format!(
                "`{}` not found in the crate's directory (`path` is relative to it)",
                lit.value()
            ),
        )
    })?;
    let text = std::fs::read_to_string(&path)
        .map_err(|e| syn::Error::new(lit.span(), format!("{}: {e}", path.display())))?;
    let derivation = croc_codegen::load(&text)
        .map_err(|e| syn::Error::new(lit.span(), format!("{}: {e}", path.display())))?;

    let selected = match &args.variants {
        None => derivation.variants.iter().collect::<Vec<_>>(),
        Some(names) => {
            let mut errors: Option<syn::Error> = None;
            let mut selected = Vec::new();
            for name in names {
                match derivation.variant(&name.to_string()) {
                    Some(v)
                        if selected
                            .iter()
                            .any(|s: &&croc_codegen::Variant| s.name == v.name) =>
                    {
                        push(
                            &mut errors,
                            syn::Error::new(name.span(), format!("variant `{name}` listed twice")),
                        );
                    }
                    Some(v) => selected.push(v),
                    None => push(
                        &mut errors,
                        syn::Error::new(
                            name.span(),
                            format!(
                                "unknown variant `{name}`: not in {} \
                                 (`cargo run -p croc-codegen-cli -- summary` lists the variants)",
                                lit.value()
                            ),
                        ),
                    ),
                }
            }
            if let Some(e) = errors {
                return Err(e);
            }
            selected
        }
    };
    let module = croc_codegen::emit::variants_module(&derivation, &selected);
    let tracked = path.to_string_lossy().into_owned();
    Ok(quote! {
        // Makes cargo rebuild the invoking crate when the derivation output changes.
        const _: &[u8] = include_bytes!(#tracked);
        #module
    })
}

fn push(errors: &mut Option<syn::Error>, e: syn::Error) {
    match errors {
        Some(all) => all.combine(e),
        None => *errors = Some(e),
    }
}

//! The `#[robot(...)]` attribute.

use syn::{Attribute, DeriveInput, LitStr};

/// What `#[robot(...)]` says.
pub struct RobotAttr {
    /// The `path = "..."` literal (its span is where file errors are reported).
    pub path: LitStr,
}

/// Finds and parses the single `#[robot(path = "...")]` attribute of `input`.
pub fn parse(input: &DeriveInput) -> syn::Result<RobotAttr> {
    let mut found: Option<(&Attribute, RobotAttr)> = None;
    for attr in input.attrs.iter().filter(|a| a.path().is_ident("robot")) {
        if let Some((first, _)) = &found {
            let mut err = syn::Error::new_spanned(attr, "duplicate #[robot(...)] attribute");
            err.combine(syn::Error::new_spanned(
                first,
                "first #[robot(...)] attribute here",
            ));
            return Err(err);
        }
        let mut path = None;
        attr.parse_nested_meta(|meta| {
            if meta.path.is_ident("path") {
                if path.is_some() {
                    return Err(meta.error("duplicate `path` in #[robot(...)]"));
                }
                let lit: LitStr = meta.value()?.parse()?;
                if lit.value().is_empty() {
                    return Err(syn::Error::new(lit.span(), "robot file path is empty"));
                }
                path = Some(lit);
                Ok(())
            } else {
                Err(meta.error("unknown #[robot(...)] key; expected `path = \"<file>.toml\"`"))
            }
        })?;
        let Some(path) = path else {
            return Err(syn::Error::new_spanned(
                attr,
                "missing `path` in #[robot(...)]; expected #[robot(path = \"<file>.toml\")]",
            ));
        };
        found = Some((attr, RobotAttr { path }));
    }
    found.map(|(_, a)| a).ok_or_else(|| {
        syn::Error::new_spanned(
            &input.ident,
            "#[derive(Robot)] needs #[robot(path = \"<file>.toml\")], a robot file relative to \
             the crate's Cargo.toml",
        )
    })
}

"""`fsmlang lsp`: a language server for FSP (diagnostics, navigation, formatting, quick fixes)."""

"""pl_lang package."""

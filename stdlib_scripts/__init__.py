"""stdlib_scripts package."""

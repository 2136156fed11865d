"""abilities package."""

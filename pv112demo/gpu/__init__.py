"""GPU side: shader programs specialized per scene, the renderer, the views and gizmos."""

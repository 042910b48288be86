"""The world and its objects: scene assembly, catalog, meshes, placement."""

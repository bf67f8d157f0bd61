// Placeholder so a library folder with no sources yet still builds.

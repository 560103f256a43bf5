// The translation unit that builds the precompiled header every in-tree plant plugin reuses
// (cmake/SmcPlugin.cmake); it has no code of its own.

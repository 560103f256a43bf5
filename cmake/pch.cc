// The translation unit that carries a precompiled header the libraries share (cmake/SmcPch.cmake);
// it has no code of its own.

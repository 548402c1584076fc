# apps/ holds three kinds of module, one folder per kind (docs/architecture.md):
#   edges/      the world outside: files, JSON and geometry input, figures (plot)
#   analyses/   the libraries that answer a question: engine (one slice), curves, sweep (over L1),
#               path, batch; the installed libcuspidal holds the engine and the edges it needs
#   frontends/  the command line and the Python module: flags, exit codes, the terminal, signals
# Dependencies point one way: frontends -> analyses -> edges; inside analyses
#   {sweep, path, batch} -> curves -> engine, and sweep, path -> curves.
# Nothing below frontends knows flags, exit codes, the terminal or signals.
add_subdirectory(edges)
add_subdirectory(analyses)
add_subdirectory(frontends)

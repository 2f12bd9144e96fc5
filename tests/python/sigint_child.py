"""The first lines of every child Python script a test stops with SIGINT (test_interrupt*.py).

A process inherits SIGINT's disposition and the signal mask across exec. A pytest started with SIGINT
ignored (``pytest ... &`` from a non-interactive shell or a script, which POSIX starts with SIGINT and
SIGQUIT ignored; ``nohup``) or blocked passes that to its children, and a Python started with SIGINT
ignored installs no KeyboardInterrupt handler: the child then runs to its end however often it is
signalled. These lines give the child what an interactive start gives: SIGINT unblocked and at Python's
KeyboardInterrupt handler (the main thread's mask, before any thread starts, so every later thread has it
too). No braces: the scripts are str.format templates."""

SIGINT_AT_DEFAULT = (
    "import signal\n"
    "signal.pthread_sigmask(signal.SIG_UNBLOCK, [signal.SIGINT])\n"
    "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
)

"""Support shared by the tests, the benchmarks and the scripts (``tests.support.browser``:
servers on free ports, headless Chromium). Importable from the repository's root."""

# Tests of simulator/ (label simulator).

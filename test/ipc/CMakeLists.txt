# Tests of ipc/ (label ipc).

# Tests of subsystem_solver/ (label ocp).

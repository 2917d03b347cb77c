# Tests of model/ (label model).

# Tests of the LCM types (label lcm).

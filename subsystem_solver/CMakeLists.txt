# subsystem_solver: the whole-body OCP on Ipopt (targets added as the module lands).

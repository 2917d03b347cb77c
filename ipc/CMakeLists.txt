# ipc: the run's shared-memory segment (targets added as the module lands).

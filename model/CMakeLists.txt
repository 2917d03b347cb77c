# model: see the folder's sources; targets are added as the module lands.

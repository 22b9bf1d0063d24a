# herd::ecs — entities with versions, sparse-set storage, views. Header-only.
herd_module(ecs INTERFACE)

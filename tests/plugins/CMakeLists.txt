# owned by the plugin work

# tools are added by the core work

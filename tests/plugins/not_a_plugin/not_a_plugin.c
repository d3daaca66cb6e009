/* An ordinary shared library named like a plugin, with no trackdyn entry point at all. */
int not_a_plugin_answer(void);
int not_a_plugin_answer(void) { return 42; }

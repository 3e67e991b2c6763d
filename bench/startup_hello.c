/* The start-up floor of dpw-bench-startup: the empty program, linked with libddsc only
   (the one library a worker cannot start without). */
int main(void) { return 0; }

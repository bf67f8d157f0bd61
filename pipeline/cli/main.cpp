// rockslide CLI — being written.
int main() { return 0; }

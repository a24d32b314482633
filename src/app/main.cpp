#include <iostream>
int main() { std::cerr << "fuselab: not built yet\n"; return 1; }

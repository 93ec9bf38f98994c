#include <iostream>
int main() { std::cout << "torq\n"; return 0; }

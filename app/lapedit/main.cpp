#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
    std::printf("lapedit %s\n", LAPEDIT_VERSION);
    return 0;
}

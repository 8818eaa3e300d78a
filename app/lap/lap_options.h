#pragma once
// placeholder, replaced by the lap CLI work
